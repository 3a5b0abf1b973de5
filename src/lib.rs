//! # symdyn
//!
//! Robot kinematics and dynamics generated from URDF at build time.
//! This crate is the facade and the command-line tool; the work is done by
//!
//! - [`model`] (`symdyn-model`): the robot [`Model`](model::Model) from URDF,
//!   joint models, spatial algebra, model errors;
//! - [`runtime`] (`symdyn-runtime`): the [`Kinematics`](runtime::Kinematics) /
//!   [`Dynamics`](runtime::Dynamics) traits, generic RNE/CRBA, IK, control,
//!   simulation and parameter identification;
//! - [`codegen`] (`symdyn-codegen`): Model → expression graph → Rust source,
//!   and the [`Builder`](codegen::Builder) for `build.rs`;
//! - [`generated`] (`symdyn-generated`): the bundled robots' generated modules.
//!
//! ## Features
//!
//! - `cli` (default): the `symdyn` binary and the crates only it uses (clap,
//!   plotters, csv, serde_json, ...). A library depending on this facade
//!   takes it with `default-features = false`; the library is the same.
//! - `rayon` (in `cli`): the runtime's `batch::par_eval`.
//!
//! ```
//! use symdyn::generated::{ur5e, Ur5e};
//! use symdyn::runtime::{Dynamics, Kinematics};
//! let q = [0.0, -1.2, 1.0, 0.3, 1.5, 0.0];
//! let tau_g = ur5e::gravity(&q);            // plain arrays in, plain arrays out
//! let m = Ur5e.mass_matrix(&q.into());      // or nalgebra types through the traits
//! assert!(m[(0, 0)] > 0.0 && tau_g[1].abs() > 1.0);
//! ```

pub use symdyn_codegen as codegen;
pub use symdyn_generated as generated;
pub use symdyn_model as model;
pub use symdyn_runtime as runtime;
