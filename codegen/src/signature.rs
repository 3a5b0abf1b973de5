//! The signatures of generated functions: their arguments and the shapes of
//! their arrays, with explicit lengths.
//!
//! Configuration and velocity vectors are distinct lengths (`Nq`, `Nv`), so a
//! joint kind with `nq ≠ nv` (a free-flyer's quaternion) changes sizes, not
//! signatures. On a fixed base (every joint `nq = nv = 1`) both are written
//! `DOF` in the emitted code; on a floating base they are `NQ` and `NV`.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// An argument array of a generated function. Its discriminant is the
/// argument id of the graph's [`Input`](crate::expr::Input)s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Arg {
    /// Joint positions `q`, length `Nq`.
    Q = 0,
    /// Joint velocities `qd`, length `Nv`.
    Qd = 1,
    /// Joint accelerations `qdd`, length `Nv`.
    Qdd = 2,
    /// Generalised forces `tau`, length `Nv`.
    Tau = 3,
    /// Inertial parameters `params`, 10 per moving body (see [`crate::params`]).
    Params = 4,
}

impl Arg {
    /// Every argument, in id order.
    pub const ALL: [Arg; 5] = [Arg::Q, Arg::Qd, Arg::Qdd, Arg::Tau, Arg::Params];

    /// The id of this argument's inputs in the graph.
    pub const fn id(self) -> u8 {
        self as u8
    }

    /// The argument with graph id `id`.
    pub fn from_id(id: u8) -> Arg {
        Arg::ALL[id as usize]
    }

    /// The emitted parameter name.
    pub fn name(self) -> &'static str {
        match self {
            Arg::Q => "q",
            Arg::Qd => "qd",
            Arg::Qdd => "qdd",
            Arg::Tau => "tau",
            Arg::Params => "params",
        }
    }

    /// The parameter name as an identifier.
    pub fn ident(self) -> Ident {
        Ident::new(self.name(), Span::call_site())
    }

    /// The array's length.
    pub fn len(self) -> Dim {
        match self {
            Arg::Q => Dim::Nq,
            Arg::Qd | Arg::Qdd | Arg::Tau => Dim::Nv,
            Arg::Params => Dim::Params,
        }
    }
}

/// One dimension of an emitted array type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    /// The configuration vector's length.
    Nq,
    /// The velocity vector's length (degrees of freedom).
    Nv,
    /// The number of inertial parameters, `10 * BODIES`.
    Params,
    /// The number of base parameters, `BASE_PARAM_COUNT`.
    BaseParams,
    /// A literal size.
    Lit(usize),
}

/// The model's vector lengths, which give [`Dim::Nq`] and [`Dim::Nv`] their sizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sizes {
    /// Length of `q`.
    pub nq: usize,
    /// Length of `qd`, `qdd`, `tau`.
    pub nv: usize,
    /// Number of inertial parameters (10 per moving body).
    pub params: usize,
    /// Number of base parameters (0 unless computed).
    pub base_params: usize,
    /// A floating base: `Nq` and `Nv` are written `NQ` and `NV`, not `DOF`.
    pub floating: bool,
}

impl Dim {
    /// The size in elements.
    pub fn size(self, sizes: &Sizes) -> usize {
        match self {
            Dim::Nq => sizes.nq,
            Dim::Nv => sizes.nv,
            Dim::Params => sizes.params,
            Dim::BaseParams => sizes.base_params,
            Dim::Lit(k) => k,
        }
    }

    /// The size as written in the emitted code of a model of `sizes`:
    /// [`Dim::tokens`], except `NQ`/`NV` on a floating base.
    pub fn tokens_in(self, sizes: &Sizes) -> TokenStream {
        match self {
            Dim::Nq if sizes.floating => quote!(NQ),
            Dim::Nv if sizes.floating => quote!(NV),
            _ => self.tokens(),
        }
    }

    /// The size as written in the emitted code of a fixed-base model.
    pub fn tokens(self) -> TokenStream {
        match self {
            // A fixed base has nq = nv: both are the module's `DOF`.
            Dim::Nq | Dim::Nv => quote!(DOF),
            Dim::Params => quote!(10 * BODIES),
            Dim::BaseParams => quote!(BASE_PARAM_COUNT),
            Dim::Lit(k) => {
                let l = Literal::usize_unsuffixed(k);
                quote!(#l)
            }
        }
    }
}
