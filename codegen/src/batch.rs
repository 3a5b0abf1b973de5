//! The `batch` submodule ([`Options::lanes`](crate::Options::lanes)): every
//! function of the module again, in structure-of-arrays form over `LANES`
//! configurations at once.
//!
//! `batch::fk(q: &[[f64; LANES]; DOF]) -> [[[f64; LANES]; 4]; 4]`: each
//! `f64` of the scalar signature becomes a row of lanes, and lane `k` of every
//! output is the scalar function of lane `k` of the inputs, bit for bit (the
//! statements are the scalar ones on the lane type of `crate::lanes`, whose
//! operators do the same `f64` operation in every lane; Rust never contracts
//! `a * b + c` into a fused multiply-add on its own). The code stays
//! straight-line and branch-free, which is what LLVM vectorises: on a target
//! with AVX2 or AVX-512 each lane loop becomes packed `vmulpd`/`vaddpd`.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::float::ScalarType;

/// The lanes a batched module may have.
pub const LANES: [usize; 3] = [2, 4, 8];

/// The source of the lane type and the lane-wise `sincos` ([`crate::lanes`])
/// for lanes of `scalar`. The template is written for `f64`, and nothing in
/// it depends on the width but the names `f64` and `u64` (its bit tricks
/// shift by `u64::BITS`), so an `f32` module's is the same text with `f32`
/// and `u32`.
fn lanes_source(scalar: ScalarType) -> String {
    let src = include_str!("lanes.rs");
    let start = src
        .find("/// One `f64` per lane")
        .expect("lanes.rs has the lane type");
    let end = src.find("#[cfg(test)]").unwrap_or(src.len());
    let text = &src[start..end];
    match scalar {
        ScalarType::F64 => text.to_string(),
        ScalarType::F32 => text.replace("f64", "f32").replace("u64", "u32"),
    }
}

/// The lane type's elementary functions: the float type's methods, or
/// `libm`'s in a no_std module. Only what the functions use: `sqrt` when one
/// takes a square root, trig only without the module's own `sincos` (a
/// no_std module must not need `libm` unless its scalar part does).
fn math(scalar: ScalarType, no_std: bool, sqrt: bool, trig: bool) -> TokenStream {
    let mut methods = TokenStream::new();
    let float = scalar.ident();
    let f = |name: &str| -> TokenStream {
        let ident = quote::format_ident!("{name}");
        if no_std {
            scalar.libm(name)
        } else {
            quote!(#float::#ident)
        }
    };
    if sqrt {
        let s = f("sqrt");
        methods.extend(quote! {
            #[inline(always)]
            fn sqrt(self) -> V {
                self.map(#s)
            }
        });
    }
    if trig {
        let (sin, cos) = (f("sin"), f("cos"));
        // `sin_cos` is `(sin, cos)`; libm has its own `sincos`.
        let pair = if no_std {
            let sincos = scalar.libm("sincos");
            quote!(#sincos(self.0[k]))
        } else {
            quote!(self.0[k].sin_cos())
        };
        methods.extend(quote! {
            #[inline(always)]
            fn sin(self) -> V {
                self.map(#sin)
            }
            #[inline(always)]
            fn cos(self) -> V {
                self.map(#cos)
            }
            #[inline(always)]
            fn sin_cos(self) -> (V, V) {
                let (mut s, mut c) = (self.0, self.0);
                for k in 0..LANES {
                    (s[k], c[k]) = #pair;
                }
                (V(s), V(c))
            }
        });
    }
    if methods.is_empty() {
        return methods;
    }
    quote! {
        impl V {
            #methods
        }
    }
}

/// What the batched functions of a module need besides themselves.
pub struct BatchModule {
    /// Number of lanes (one of [`LANES`]).
    pub lanes: usize,
    /// The float type of the lanes.
    pub scalar: ScalarType,
    /// The module is for `#![no_std]`.
    pub no_std: bool,
    /// The functions use the lane-wise `sincos` (else `V::sin_cos`).
    pub fast_trig: bool,
    /// Some function takes a square root.
    pub sqrt: bool,
}

impl BatchModule {
    /// `pub mod batch { .. }` holding `functions` (from
    /// [`emit_batched_function`](crate::emit::emit_batched_function)).
    pub fn item(&self, functions: Vec<syn::Item>) -> syn::Item {
        let lanes = Literal::usize_unsuffixed(self.lanes);
        let math = math(self.scalar, self.no_std, self.sqrt, !self.fast_trig);
        let src = lanes_source(self.scalar);
        let mut template: TokenStream = src.parse().expect("lanes.rs is valid Rust");
        if !self.fast_trig {
            // Without the module's own sincos the batch has none either:
            // `V::sin_cos` calls the scalar functions the scalar module calls.
            let cut = src
                .find("/// `(sin x, cos x)` of every lane")
                .expect("lanes.rs has sincos");
            template = src[..cut].parse().expect("lanes.rs is valid Rust");
        }
        let doc = format!(
            " The module's functions over {} configurations at once, in structure-of-arrays form.",
            self.lanes
        );
        let float = self.scalar.name();
        let lines = [
            format!(" Every `{float}` of a scalar argument or result is a row of `LANES` values,"),
            format!(" one per configuration (lane): `fk(q: &[[{float}; LANES]; DOF])` returns"),
            format!(" `[[[{float}; LANES]; 4]; 4]`, and lane `k` of every output is the scalar"),
        ];
        let mut module: syn::ItemMod = syn::parse_quote! {
            #[doc = #doc]
            ///
            #(#[doc = #lines])*
            /// function of lane `k` of the inputs, bit for bit. The code is the scalar
            /// code lane by lane, straight-line and branch-free, so that the compiler
            /// emits packed vector instructions (build with `-C target-cpu=native`,
            /// or at least AVX2, for 256- or 512-bit registers).
            #[allow(clippy::all, clippy::pedantic, clippy::nursery, unused_parens, dead_code, unused_imports)]
            pub mod batch {
                use super::*;
                /// Configurations per call.
                pub const LANES: usize = #lanes;
                #template
                #math
            }
        };
        module
            .content
            .as_mut()
            .expect("an inline module")
            .1
            .extend(functions);
        syn::Item::Mod(module)
    }
}
