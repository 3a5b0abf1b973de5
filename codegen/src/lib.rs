//! # symdyn-codegen
//!
//! Reads a robot [`Model`](symdyn_model::Model) and emits specialised,
//! unrolled, allocation-free Rust for its kinematics and dynamics. It
//! depends on `symdyn-model` and `symdyn-algorithms`, not on the runtime.
//! It writes no algorithm of its own: it runs `symdyn_algorithms`' (the
//! ones the runtime runs on `f64`) on a symbolic scalar, whose arithmetic
//! records the expression graph. The pipeline, one module per stage:
//!
//! - [`expr`]: the hash-consed expression graph (sharing, folding,
//!   differentiation, operation counts);
//! - [`scalar`]: the graph's node handle as a `Scalar`, and the scope in which
//!   its arithmetic appends to a graph; [`params`]: the one accessor of the
//!   inertial parameters (constants or inputs);
//! - [`kinematics`], [`rnea`], [`crba`], [`rnea_derivatives`],
//!   [`forward_dynamics`], [`energy`], [`centroidal`], [`floating_coriolis`],
//!   [`coriolis_composite`]: the generic algorithms run on handles;
//!   [`christoffel`]: Γ by symbolic differentiation of `M`;
//! - [`functions`]: the table of generated functions, each with its
//!   [`signature`] and builder;
//! - [`emit`]: expressions → Rust syntax trees, in the float type of
//!   [`float`] (`f64`, or `f32` for single-precision FPUs); [`mod@generate`]: the whole
//!   module (validation, the loop over the table, header, constants);
//! - [`options`]: every option of generation declared once, from which come
//!   [`Options`], [`Setting`], the [`Builder`]'s setters and the command line's flags;
//! - [`Builder`]: the `build.rs` entry point; [`GenerateError`]: its errors;
//! - [`tape`]: a function's operations evaluated in `f64` or `f32` as
//!   emitted, with a running error bound; [`precision`]: the study of `f32`
//!   modules against `f64` on random states.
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

pub mod batch;
pub mod builder;
pub mod centroidal;
pub mod christoffel;
pub mod coriolis_composite;
pub mod crba;
pub mod emit;
pub mod energy;
pub mod error;
pub mod expr;
pub mod float;
pub mod floating_coriolis;
pub mod forward_dynamics;
pub mod functions;
pub mod generate;
pub mod kinematics;
mod lanes;
pub mod options;
pub mod params;
pub mod precision;
pub mod rnea;
pub mod rnea_derivatives;
pub mod scalar;
pub mod signature;
pub mod sincos;
pub mod tape;

// The `sincos`, `sincos_kernel` and `sincos_outlined` that modules carry with
// `fast_trig` on, compiled from the very text that is emitted
// (`sincos::SOURCE`) and private here as there, so that the tests of `sincos`
// and of the batch template (`lanes`) check what modules run.
include!("sincos_kernel.rs");

pub use builder::{BuildError, Builder};
pub use error::{GenerateError, GenerateErrorKind, Remedy};
pub use float::ScalarType;
pub use functions::{BaseParams, FormulationChoice, Function, FunctionDef, Lowering, Needs, Scope};
pub use generate::{
    CoriolisChoice, CoriolisForm, GENERATOR_VERSION, Generated, Lowered, Options, generate,
    generate_with, lower, lower_with, sanitize_ident,
};
pub use options::{OutOfRange, Setting};
pub use signature::{Arg, Dim};
