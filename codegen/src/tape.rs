//! A function's expressions as a flat program (a tape), evaluated in `f64`
//! or `f32` operation for operation as the emitted code does, and with a
//! running bound on the rounding error of that evaluation.
//!
//! The emitted statements are the live nodes of the graph in topological
//! order, one IEEE operation each (`a + (−y)` printed as `a − y` and a
//! constant factor written last change no bit; Rust never fuses `a·b + c`),
//! with every constant rounded once to the module's type. [`Tape::eval`]
//! does the same operations in the same order, so in `f32` it gives the `f32`
//! module's results bit for bit (tests check it against a compiled module),
//! without compiling a module per robot: the precision study of `symdyn
//! precision` and the tests of robots that are never compiled run on it.
//!
//! [`Tape::error_bound`] is Wilkinson's running error analysis: alongside
//! the values it propagates, node by node, a bound on how far the value
//! computed in the target type can be from the exact one, from the model
//! `fl(a ∘ b) = (a ∘ b)(1 + δ)`, `|δ| ≤ u`. The bound accounts for the
//! operation count (every node adds `u·|value|`) and for the condition of
//! the computation (a sum of large terms that cancel keeps their errors).

use std::ops::{Add, Div, Mul, Neg};

use crate::expr::{Graph, Id, Node};
use crate::float::ScalarType;

#[derive(Clone, Copy, Debug)]
enum Op {
    Const(f64),
    /// Element `index` of argument `arg` (its position in the signature).
    Input {
        arg: u8,
        index: u16,
    },
    Sin {
        arg: u8,
        index: u16,
        scale: f64,
    },
    Cos {
        arg: u8,
        index: u16,
        scale: f64,
    },
    Add(u32, u32),
    Mul(u32, u32),
    Neg(u32),
    Div(u32, u32),
    Sqrt(u32),
}

/// The live nodes of some outputs of a graph, as a program over slots.
#[derive(Clone, Debug)]
pub struct Tape {
    ops: Vec<Op>,
    outputs: Vec<u32>,
    fast_trig: bool,
}

/// The float types a [`Tape`] runs in: `f64` and `f32`.
pub trait TapeFloat:
    Copy + Add<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// The emitted code's type.
    const SCALAR: ScalarType;
    /// `x` rounded to the type (as the literal is read).
    fn round(x: f64) -> Self;
    /// The value, widened.
    fn widen(self) -> f64;
    /// The square root.
    fn sqrt(self) -> Self;
    /// `(sin, cos)`: the module's own `sincos` with `fast_trig`, else the
    /// standard library's.
    fn sin_cos(self, fast_trig: bool) -> (Self, Self);
}

impl TapeFloat for f64 {
    const SCALAR: ScalarType = ScalarType::F64;
    fn round(x: f64) -> f64 {
        x
    }
    fn widen(self) -> f64 {
        self
    }
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    fn sin_cos(self, fast_trig: bool) -> (f64, f64) {
        if fast_trig {
            crate::sincos(self)
        } else {
            f64::sin_cos(self)
        }
    }
}

impl TapeFloat for f32 {
    const SCALAR: ScalarType = ScalarType::F32;
    fn round(x: f64) -> f32 {
        x as f32
    }
    fn widen(self) -> f64 {
        self as f64
    }
    fn sqrt(self) -> f32 {
        f32::sqrt(self)
    }
    fn sin_cos(self, fast_trig: bool) -> (f32, f32) {
        if fast_trig {
            crate::sincos::single::sin_cos(self)
        } else {
            f32::sin_cos(self)
        }
    }
}

impl Tape {
    /// The program of `outputs` of `g`, whose inputs are the arguments
    /// `args` (argument ids, in signature order). `fast_trig` as the module
    /// was generated ([`Options::fast_trig`](crate::Options::fast_trig)).
    pub fn new(g: &Graph, outputs: &[Id], args: &[u8], fast_trig: bool) -> Tape {
        let live = g.live(outputs);
        let mut slot = vec![u32::MAX; g.len()];
        let mut ops = Vec::new();
        let position = |arg: u8| {
            args.iter()
                .position(|&a| a == arg)
                .expect("input of a declared argument") as u8
        };
        for i in 0..g.len() {
            if !live[i] {
                continue;
            }
            let s = |id: Id| slot[id.index()];
            let op = match g.node(Id::from_index(i)) {
                Node::Const(b) => Op::Const(f64::from_bits(b)),
                Node::Input(x) => Op::Input {
                    arg: position(x.arg),
                    index: x.index,
                },
                Node::Sin(a) => Op::Sin {
                    arg: position(a.input.arg),
                    index: a.input.index,
                    scale: a.scale(),
                },
                Node::Cos(a) => Op::Cos {
                    arg: position(a.input.arg),
                    index: a.input.index,
                    scale: a.scale(),
                },
                Node::Add(a, b) => Op::Add(s(a), s(b)),
                Node::Mul(a, b) => Op::Mul(s(a), s(b)),
                Node::Neg(a) => Op::Neg(s(a)),
                Node::Div(a, b) => Op::Div(s(a), s(b)),
                Node::Sqrt(a) => Op::Sqrt(s(a)),
            };
            slot[i] = ops.len() as u32;
            ops.push(op);
        }
        let outputs = outputs.iter().map(|o| slot[o.index()]).collect();
        Tape {
            ops,
            outputs,
            fast_trig,
        }
    }

    /// Operations on the tape (live nodes, constants and inputs included).
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether the tape is empty (no outputs).
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.outputs.len()
    }

    /// The outputs (flattened row-major, as the function returns them) for
    /// the argument arrays `args`, computed in `T` as the emitted code
    /// computes them. `values` is scratch, reused across calls.
    pub fn eval<T: TapeFloat>(&self, args: &[&[T]], values: &mut Vec<T>, out: &mut Vec<T>) {
        values.clear();
        values.reserve(self.ops.len());
        let angle = |arg: u8, index: u16, scale: f64| {
            let x = args[arg as usize][index as usize];
            // A mimic joint's angle is `q[i] * scale` in the emitted code.
            if scale == 1.0 { x } else { x * T::round(scale) }
        };
        for op in &self.ops {
            let v = |k: u32| values[k as usize];
            let x = match *op {
                Op::Const(c) => T::round(c),
                Op::Input { arg, index } => args[arg as usize][index as usize],
                Op::Sin { arg, index, scale } => angle(arg, index, scale).sin_cos(self.fast_trig).0,
                Op::Cos { arg, index, scale } => angle(arg, index, scale).sin_cos(self.fast_trig).1,
                Op::Add(a, b) => v(a) + v(b),
                Op::Mul(a, b) => v(a) * v(b),
                Op::Neg(a) => -v(a),
                Op::Div(a, b) => v(a) / v(b),
                Op::Sqrt(a) => v(a).sqrt(),
            };
            values.push(x);
        }
        out.clear();
        out.extend(self.outputs.iter().map(|&k| values[k as usize]));
    }

    /// For the argument arrays `args` (exact, and exactly representable in
    /// the target type: the emitted code then reads the same numbers), the
    /// outputs computed in `f64` (`values`) and, per output, a bound on
    /// `|computed − exact|` for the evaluation in a type of unit roundoff `u`
    /// whose constants are rounded as `constants` rounds them, with sines and
    /// cosines within `trig_error` (absolute) of the exact ones.
    ///
    /// The bound is first order in `u` plus the products of errors that the
    /// propagation meets (`e_a·e_b`), so it holds for errors much smaller
    /// than the values; a divisor or square-root argument whose bound covers
    /// zero gives `inf`. Per node, with `e_a`, `e_b` the operands' bounds:
    ///
    /// ```text
    /// constant c     |round(c) − c|                  input   0
    /// a + b          e_a + e_b + u (|a + b| + e_a + e_b)
    /// a · b          e + u (|a b| + e),  e = |a| e_b + |b| e_a + e_a e_b
    /// a / b          e + u (|a/b| + e),  e = (e_a + |a/b| e_b) / (|b| − e_b)
    /// √a             e + u (√a + e),     e = e_a / (√a + √(a − e_a))
    /// sin, cos (s·x) e_θ + trig_error,   e_θ = |x| |round(s) − s| + u |s x|  (0 when s = 1)
    /// ```
    pub fn error_bound(
        &self,
        args: &[&[f64]],
        u: f64,
        constants: ScalarType,
        trig_error: f64,
        values: &mut Vec<f64>,
        bounds: &mut Vec<f64>,
    ) {
        let mut val: Vec<f64> = Vec::with_capacity(self.ops.len());
        let mut err: Vec<f64> = Vec::with_capacity(self.ops.len());
        for op in &self.ops {
            let v = |k: u32| val[k as usize];
            let e = |k: u32| err[k as usize];
            let trig = |arg: u8, index: u16, scale: f64, sin: bool| {
                let x: f64 = args[arg as usize][index as usize];
                let theta = x * scale;
                let e_theta = if scale == 1.0 {
                    0.0
                } else {
                    x.abs() * (constants.round(scale) - scale).abs() + u * theta.abs()
                };
                let value = if self.fast_trig {
                    crate::sincos(theta)
                } else {
                    theta.sin_cos()
                };
                (if sin { value.0 } else { value.1 }, e_theta + trig_error)
            };
            let (x, ex) = match *op {
                Op::Const(c) => (c, (constants.round(c) - c).abs()),
                Op::Input { arg, index } => (args[arg as usize][index as usize], 0.0),
                Op::Sin { arg, index, scale } => trig(arg, index, scale, true),
                Op::Cos { arg, index, scale } => trig(arg, index, scale, false),
                Op::Add(a, b) => {
                    let x = v(a) + v(b);
                    let e0 = e(a) + e(b);
                    (x, e0 + u * (x.abs() + e0))
                }
                Op::Mul(a, b) => {
                    let x = v(a) * v(b);
                    let e0 = v(a).abs() * e(b) + v(b).abs() * e(a) + e(a) * e(b);
                    (x, e0 + u * (x.abs() + e0))
                }
                Op::Neg(a) => (-v(a), e(a)),
                Op::Div(a, b) => {
                    let x = v(a) / v(b);
                    let room = v(b).abs() - e(b);
                    let e0 = if room > 0.0 {
                        (e(a) + x.abs() * e(b)) / room
                    } else {
                        f64::INFINITY
                    };
                    (x, e0 + u * (x.abs() + e0))
                }
                Op::Sqrt(a) => {
                    let x = v(a).sqrt();
                    let e0 = if v(a) - e(a) > 0.0 {
                        e(a) / (x + (v(a) - e(a)).sqrt())
                    } else {
                        (v(a).abs() + e(a)).sqrt()
                    };
                    (x, e0 + u * (x.abs() + e0))
                }
            };
            val.push(x);
            err.push(ex);
        }
        values.clear();
        values.extend(self.outputs.iter().map(|&k| val[k as usize]));
        bounds.clear();
        bounds.extend(self.outputs.iter().map(|&k| err[k as usize]));
    }

    /// [`error_bound`](Self::error_bound) of the difference between this
    /// function evaluated in `f32` and in `f64`, at arguments exactly
    /// representable in `f32`: `|f32 − f64| ≤ |f32 − exact| + |f64 − exact|`,
    /// which the bound for the unit roundoff `u₃₂ + u₆₄`, the `f32`
    /// constants and the trig error of both kernels covers (the bound is a
    /// polynomial in `u` with non-negative coefficients and no constant
    /// term, so the bound of a sum of roundoffs is at least the sum of the
    /// bounds).
    pub fn f32_against_f64_bound(
        &self,
        args: &[&[f64]],
        values: &mut Vec<f64>,
        bounds: &mut Vec<f64>,
    ) {
        let u = ScalarType::F32.unit_roundoff() + ScalarType::F64.unit_roundoff();
        let trig = crate::sincos::SINCOS_F32_ERROR_UNITS * ScalarType::F32.unit_roundoff()
            + crate::sincos::SINCOS_F64_ERROR_UNITS * ScalarType::F64.unit_roundoff();
        self.error_bound(args, u, ScalarType::F32, trig, values, bounds);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cancellation_keeps_the_error_of_its_terms() {
        // (x + y) − y with y = 1e4: the result is x, its error that of the big sum.
        let mut g = Graph::new();
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let s = g.add(x, y);
        let d = g.sub(s, y);
        let tape = Tape::new(&g, &[d], &[0], true);
        let args = [0.1f32 as f64, 1e4];
        let (mut v, mut b) = (Vec::new(), Vec::new());
        tape.f32_against_f64_bound(&[&args], &mut v, &mut b);
        // ≈ u·1e4 from the sum, far above u·|result|.
        assert!(b[0] > 1e4 * 5e-8 && b[0] < 1e4 * 2e-7, "{}", b[0]);
        let (mut scratch, mut out) = (Vec::new(), Vec::new());
        tape.eval::<f32>(&[&[0.1f32, 1e4]], &mut scratch, &mut out);
        assert!((out[0] as f64 - v[0]).abs() <= b[0]);
        assert!(
            out[0] != 0.1f32,
            "the sum rounded: the bound is not vacuous here"
        );
    }

    #[test]
    fn f32_evaluation_matches_the_operations_of_emitted_code() {
        let mut g = Graph::new();
        let q = g.input(0, 0);
        let c = g.cos(q);
        let k = g.constant(0.1);
        let m = g.mul(c, k);
        let r = g.add(m, q);
        let tape = Tape::new(&g, &[r], &[0], true);
        let (mut scratch, mut out) = (Vec::new(), Vec::new());
        tape.eval::<f32>(&[&[0.7f32]], &mut scratch, &mut out);
        let want = crate::sincos::single::sin_cos(0.7f32).1 * 0.1f32 + 0.7f32;
        assert_eq!(out[0].to_bits(), want.to_bits());
    }
}
