//! # symdyn-model
//!
//! The robot model that symdyn's generator and its generic algorithms share,
//! so that the two can never disagree about the robot:
//!
//! - [`Model`]: the kinematic tree after loading a URDF or MJCF file
//!   ([`Model::from_file`], [`Model::from_urdf_file`], [`Model::from_mjcf_file`]),
//!   fixed joints merged, validated, with every error naming the file, the
//!   element and the problem ([`ModelError`]);
//! - [`joint`]: joint models with their configuration and velocity sizes
//!   (`nq`, `nv`), coordinate offsets (`idx_q`, `idx_v`), configuration map and
//!   motion subspace;
//! - [`spatial`]: spatial (6-D) motion, force and inertia algebra;
//! - [`params`]: the inertial parameters of the bodies and the base parameters;
//! - [`RigidTransform`] and [`Inertia`].
//!
//! It depends on no other symdyn crate.
//!
//! Features: `std` (default) is the [`Model`], its joints and errors and
//! URDF and MJCF loading. Without it the crate is `#![no_std]` and holds what a robot
//! needs at run time, with nothing but `core`: [`RigidTransform`], [`Inertia`]
//! and the [`spatial`] algebra (symdyn-runtime's IK, control and simulation
//! over generated robots build on that). `testing` (implies `std`): random
//! URDF robots for property tests.
//!
//! ```
//! use symdyn_model::Model;
//! let urdf = r#"<robot name="one">
//!   <link name="base"/><link name="arm"/>
//!   <joint name="j" type="prismatic">
//!     <parent link="base"/><child link="arm"/><axis xyz="0 0 2"/>
//!     <limit lower="0" upper="0.5" effort="10" velocity="1"/>
//!   </joint></robot>"#;
//! let model = Model::from_urdf_str(urdf, "one.urdf").unwrap();
//! assert_eq!((model.nq(), model.nv()), (1, 1));
//! let joint = &model.joints[0];
//! assert_eq!(joint.axis, nalgebra::Vector3::z()); // normalised
//! let x = joint.transform(&[0.25]);
//! assert_eq!(x.translation.z, 0.25);
//! ```

#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(feature = "std")]
mod builder;
#[cfg(feature = "std")]
pub mod error;
pub mod inertia;
#[cfg(feature = "std")]
pub mod joint;
#[cfg(feature = "std")]
mod mjcf;
#[cfg(feature = "std")]
pub mod model;
#[cfg(feature = "std")]
pub mod params;
pub mod spatial;
#[cfg(feature = "testing")]
pub mod testing;
pub mod transform;
#[cfg(feature = "std")]
mod urdf;

#[cfg(feature = "std")]
pub use builder::{
    BodyId, Element, FREE_FLYER_NAME, JointSpec, Limits, LinkInertia, MimicSpec, ModelBuilder,
    Parent, Problem, Wording,
};
#[cfg(feature = "std")]
pub use error::{ModelError, ModelErrorKind, ModelWarning};
pub use inertia::Inertia;
#[cfg(feature = "std")]
pub use joint::{Joint, JointKind, Mimic, axis_angle, quaternion_to_rotation};
#[cfg(feature = "std")]
pub use mjcf::{WORLD_LINK, is_mjcf};
#[cfg(feature = "std")]
pub use model::{Base, LinkFrame, Model};
pub use spatial::{Force, Motion, SpatialInertia};
pub use transform::RigidTransform;
