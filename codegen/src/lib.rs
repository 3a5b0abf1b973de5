//! # symdyn-codegen
//!
//! Reads a robot [`Model`](symdyn_model::Model) and emits specialised,
//! unrolled, allocation-free Rust for its kinematics and dynamics. The
//! pipeline, one module per stage:
//!
//! - [`expr`]: the hash-consed expression graph (sharing, folding,
//!   differentiation, operation counts);
//! - [`sym`], [`kinematics`], [`rnea`], [`crba`], [`christoffel`],
//!   [`forward_dynamics`], [`energy`]: the robot's quantities built as
//!   expressions;
//! - [`emit`]: expressions → Rust syntax trees; [`mod@generate`]: the whole module;
//! - [`Builder`]: the `build.rs` entry point.
//!
//! ```
//! use symdyn_codegen::{generate, Options};
//! let urdf = r#"<robot name="one">
//!   <link name="base"/>
//!   <link name="arm"><inertial><mass value="1"/>
//!     <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
//!   <joint name="j" type="continuous">
//!     <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
//!   </joint></robot>"#;
//! let model = symdyn_model::Model::from_urdf_str(urdf, "one.urdf").unwrap();
//! let module = generate(&model, &Options::default()).unwrap();
//! assert!(module.source.contains("pub fn fk(q: &[f64; DOF]) -> [[f64; 4]; 4]"));
//! ```

// Index loops mirror the formulas (Γ_ijk, M_ij); iterator rewrites would obscure them.
#![allow(clippy::needless_range_loop)]

pub mod builder;
pub mod christoffel;
pub mod crba;
pub mod emit;
pub mod energy;
pub mod expr;
pub mod forward_dynamics;
pub mod generate;
pub mod kinematics;
pub mod rnea;
pub mod sincos;
pub mod sym;

pub use builder::{BuildError, Builder};
pub use generate::{
    CoriolisForm, Function, GENERATOR_VERSION, Generated, Lowered, Options, generate, lower,
    sanitize_ident,
};
