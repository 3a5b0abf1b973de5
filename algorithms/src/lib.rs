//! # symdyn-algorithms
//!
//! symdyn's rigid-body algorithms, each written once over a [`Scalar`]:
//! the numeric runtime runs them on `f64` (or `f32`), the code generator on
//! a handle into its expression graph, which records them as the emitted
//! code. Pinocchio's code generator works the same way, running its `rnea`
//! on a symbolic scalar.
//!
//! The pipeline: a [`symdyn_model::Model`] → [`joint`] models (one
//! [`JointModel`] implementation per kind, with its [`configuration`] space)
//! and the [`algebra`] and [`spatial`] algebra over a scalar → the
//! recursions: [`kinematics`] (placements, poses, Jacobians), [`rnea`],
//! [`crba`], [`rnea_derivatives`], [`forward_dynamics`] (the sparse `LᵀDL`
//! solve), [`energy`], [`coriolis`] and [`centroidal`]. Per-body values live in
//! an [`Arena`]: stack arrays for the allocation-free runtime, vectors for the
//! generator.
//!
//! Choices only a symbolic scalar can make (which formulation folds to fewer
//! operations) are parameters of the algorithm, chosen by the caller; the
//! one question an algorithm asks its scalar is
//! [`Scalar::is_structural_zero`], whose numeric answer never changes a result.
//!
//! ```
//! use symdyn_algorithms::{Inertia, Placements, Stack, rnea};
//! use symdyn_model::Model;
//!
//! let urdf = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="arm"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
//!     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
//!   <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
//!     <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
//! </robot>"#;
//! let model = Model::from_urdf_str(urdf, "pendulum.urdf").unwrap();
//! let gravity = nalgebra::Vector3::new(0.0, 0.0, -9.81);
//! // The same algorithm in double and in single precision.
//! let q = [0.0];
//! let x = Placements::<f64, Stack<1>>::new(&model, &q);
//! let mut tau = [0.0];
//! rnea::rnea::<f64, Stack<1>>(&model, &x.local, |i| Inertia::constant(&model.joints[i].inertia),
//!     &[0.0], &[0.0], &gravity, &mut tau);
//! // 2 kg at 0.5 m along +x, arm horizontal: gravity's moment about +y is
//! // +m g l, so the joint must supply τ = −m g l to hold it.
//! assert!((tau[0] + 2.0 * 9.81 * 0.5).abs() < 1e-12);
//! let x32 = Placements::<f32, Stack<1>>::new(&model, &[0.0f32]);
//! let mut tau32 = [0.0f32];
//! rnea::rnea::<f32, Stack<1>>(&model, &x32.local, |i| Inertia::constant(&model.joints[i].inertia),
//!     &[0.0], &[0.0], &gravity, &mut tau32);
//! assert!((tau32[0] + 9.81).abs() < 1e-5);
//! ```

// Index loops mirror the formulas (M_ij, I_ij); iterator rewrites would obscure them.
#![allow(clippy::needless_range_loop)]

pub mod algebra;
pub mod centroidal;
pub mod configuration;
pub mod coriolis;
pub mod crba;
pub mod energy;
pub mod forward_dynamics;
pub mod joint;
pub mod kinematics;
pub mod rnea;
pub mod rnea_derivatives;
pub mod scalar;
pub mod spatial;
pub mod workspace;

pub use algebra::Transform;
pub use configuration::ConfigurationSpace;
pub use joint::{AnyJoint, JointModel, JointView};
pub use kinematics::Placements;
pub use rnea_derivatives::{BodyInertia, Formulation, OwnRow};
pub use scalar::Scalar;
pub use spatial::{Force, Inertia, Motion};
pub use workspace::{Arena, Heap, Stack};
