//! The scalar the algorithms are written over.
//!
//! Every algorithm of this crate is generic over [`Scalar`], so that one
//! source serves the numeric runtime (`f64`, `f32`) and the code generator,
//! whose scalar is a handle into an expression graph: running the algorithm
//! on handles records it, as Pinocchio's code generator records `rnea` with
//! a CppAD scalar.
//!
//! The order of arithmetic in the algorithms is deliberate: a symbolic
//! scalar creates its nodes in evaluation order, and that order is the order
//! of the emitted statements.

use core::fmt::Debug;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// A real number as the algorithms see it.
pub trait Scalar:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The model constant `c` (rounded once, for a narrower scalar; folded at
    /// once by a symbolic one).
    fn constant(c: f64) -> Self;
    /// `sin(self)`.
    fn sin(self) -> Self;
    /// `cos(self)`.
    fn cos(self) -> Self;
    /// `√self`.
    fn sqrt(self) -> Self;

    /// `0`.
    fn zero() -> Self {
        Self::constant(0.0)
    }
    /// `1`.
    fn one() -> Self {
        Self::constant(1.0)
    }
    /// True when the value is zero whatever the inputs, as a symbolic scalar
    /// knows of a folded zero: lets an algorithm skip work that can only
    /// produce zeros. Numbers answer `false` (the work is done and gives
    /// zeros), so the answer never changes a result.
    fn is_structural_zero(self) -> bool {
        false
    }
}

impl Scalar for f64 {
    fn constant(c: f64) -> Self {
        c
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

impl Scalar for f32 {
    fn constant(c: f64) -> Self {
        c as f32
    }
    fn sin(self) -> Self {
        f32::sin(self)
    }
    fn cos(self) -> Self {
        f32::cos(self)
    }
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
}
