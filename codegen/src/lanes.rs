//! The lane type and the lane-wise `sincos` that a module's `batch`
//! submodule carries (see [`crate::batch`]); compiled here too, with four
//! lanes, so that they are tested.
//!
//! Every operation is a loop over the lanes doing, lane by lane, exactly the
//! `f64` operation the scalar code does (an `f32` module's template is this
//! text with `f64` and `u64` read as `f32` and `u32`, see [`crate::batch`]): LLVM turns the loops into packed
//! instructions, and lane `k` is bit-identical to the scalar function of
//! lane `k`'s inputs. A SIMD crate would do the same arithmetic but make
//! generated modules depend on it; BENCHMARKS.md ("Batched evaluation") has
//! the measurement that picked plain arrays.

#![allow(clippy::all, clippy::pedantic, clippy::nursery, dead_code)]

/// Lanes of the template as compiled in this crate.
const LANES: usize = 4;

// In a generated module, the scalar module's (`use super::*`); here the
// crate's copy of the same text (`crate::sincos::SOURCE`).
use crate::sincos_kernel;

impl V {
    fn sqrt(self) -> V {
        self.map(f64::sqrt)
    }
}

/// One `f64` per lane: the value of a temporary for `LANES` configurations.
#[derive(Clone, Copy)]
struct V([f64; LANES]);

impl V {
    /// `f` of every lane.
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> V {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] = f(self.0[k]);
        }
        V(r)
    }
}

// `V op V`, `V op f64` and `f64 op V`: the emitted statements read as the
// scalar ones, with constants as `f64` literals.
impl core::ops::Add for V {
    type Output = V;
    #[inline(always)]
    fn add(self, b: V) -> V {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] = self.0[k] + b.0[k];
        }
        V(r)
    }
}

impl core::ops::Add<f64> for V {
    type Output = V;
    #[inline(always)]
    fn add(self, b: f64) -> V {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] = self.0[k] + b;
        }
        V(r)
    }
}

impl core::ops::Add<V> for f64 {
    type Output = V;
    #[inline(always)]
    fn add(self, b: V) -> V {
        let mut r = b.0;
        for k in 0..LANES {
            r[k] = self + b.0[k];
        }
        V(r)
    }
}

impl core::ops::Sub for V {
    type Output = V;
    #[inline(always)]
    fn sub(self, b: V) -> V {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] = self.0[k] - b.0[k];
        }
        V(r)
    }
}

impl core::ops::Sub<f64> for V {
    type Output = V;
    #[inline(always)]
    fn sub(self, b: f64) -> V {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] = self.0[k] - b;
        }
        V(r)
    }
}

impl core::ops::Sub<V> for f64 {
    type Output = V;
    #[inline(always)]
    fn sub(self, b: V) -> V {
        let mut r = b.0;
        for k in 0..LANES {
            r[k] = self - b.0[k];
        }
        V(r)
    }
}

impl core::ops::Mul for V {
    type Output = V;
    #[inline(always)]
    fn mul(self, b: V) -> V {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] = self.0[k] * b.0[k];
        }
        V(r)
    }
}

impl core::ops::Mul<f64> for V {
    type Output = V;
    #[inline(always)]
    fn mul(self, b: f64) -> V {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] = self.0[k] * b;
        }
        V(r)
    }
}

impl core::ops::Mul<V> for f64 {
    type Output = V;
    #[inline(always)]
    fn mul(self, b: V) -> V {
        let mut r = b.0;
        for k in 0..LANES {
            r[k] = self * b.0[k];
        }
        V(r)
    }
}

impl core::ops::Div for V {
    type Output = V;
    #[inline(always)]
    fn div(self, b: V) -> V {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] = self.0[k] / b.0[k];
        }
        V(r)
    }
}

impl core::ops::Div<f64> for V {
    type Output = V;
    #[inline(always)]
    fn div(self, b: f64) -> V {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] = self.0[k] / b;
        }
        V(r)
    }
}

impl core::ops::Div<V> for f64 {
    type Output = V;
    #[inline(always)]
    fn div(self, b: V) -> V {
        let mut r = b.0;
        for k in 0..LANES {
            r[k] = self / b.0[k];
        }
        V(r)
    }
}

impl core::ops::Neg for V {
    type Output = V;
    #[inline(always)]
    fn neg(self) -> V {
        let mut r = self.0;
        for k in 0..LANES {
            r[k] = -self.0[k];
        }
        V(r)
    }
}

/// `(sin x, cos x)` of every lane: the module's scalar `sincos_kernel` (so
/// bit-identical to its `sincos`), with the quadrant chosen by bit masks
/// instead of an indexed load, so that the lanes stay in registers.
#[inline(always)]
fn sincos(x: V) -> (V, V) {
    let mut sin = x.0;
    let mut cos = x.0;
    for i in 0..LANES {
        let (kr, s, c) = sincos_kernel(x.0[i]);
        // Quadrant q: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
        let q = kr.to_bits();
        let swap = (q & 1).wrapping_neg();
        let (sb, cb) = (s.to_bits(), c.to_bits());
        let sin_bits = (sb & !swap) | (cb & swap);
        let cos_bits = (cb & !swap) | (sb & swap);
        // Bit 1 of the quadrant shifted to the sign bit.
        sin[i] = f64::from_bits(sin_bits ^ ((q & 2) << (u64::BITS - 2)));
        cos[i] = f64::from_bits(cos_bits ^ ((q.wrapping_add(1) & 2) << (u64::BITS - 2)));
    }
    (V(sin), V(cos))
}

#[cfg(test)]
mod tests {
    use super::{LANES, V, sincos};

    #[test]
    fn lane_sincos_is_bit_identical_to_the_scalar_one() {
        let mut xs: Vec<f64> = (-100_000..=100_000).map(|i| i as f64 * 1.7e-4).collect();
        xs.extend((-400..=400).map(|k| k as f64 * std::f64::consts::FRAC_PI_4));
        xs.extend([0.0, -0.0, 1e-300, -1e-300, 1.5e6, -1.5e6, 1e15, -3e15]);
        xs.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        for chunk in xs.chunks(LANES) {
            let mut lanes = [0.25; LANES];
            lanes[..chunk.len()].copy_from_slice(chunk);
            let (s, c) = sincos(V(lanes));
            for k in 0..LANES {
                let (ws, wc) = crate::sincos(lanes[k]);
                let same =
                    |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                assert!(
                    same(s.0[k], ws),
                    "sin {:e}: {:e} vs {:e}",
                    lanes[k],
                    s.0[k],
                    ws
                );
                assert!(
                    same(c.0[k], wc),
                    "cos {:e}: {:e} vs {:e}",
                    lanes[k],
                    c.0[k],
                    wc
                );
            }
        }
    }

    #[test]
    fn operators_are_the_scalar_ones_lane_by_lane() {
        let a = V([1.5, -2.25, 3.0e-8, 7.0]);
        let b = V([0.1, 3.0, -1.0e5, 0.3]);
        let checks: [(V, fn(f64, f64) -> f64); 4] = [
            (a + b, |x, y| x + y),
            (a - b, |x, y| x - y),
            (a * b, |x, y| x * y),
            (a / b, |x, y| x / y),
        ];
        for (got, f) in checks {
            for k in 0..LANES {
                assert_eq!(got.0[k].to_bits(), f(a.0[k], b.0[k]).to_bits());
            }
        }
        for k in 0..LANES {
            assert_eq!((a * 0.7).0[k], a.0[k] * 0.7);
            assert_eq!((0.7 - a).0[k], 0.7 - a.0[k]);
            assert_eq!((0.7 / a).0[k], 0.7 / a.0[k]);
            assert_eq!((-a).0[k], -a.0[k]);
            assert_eq!(a.sqrt().0[k].to_bits(), a.0[k].sqrt().to_bits());
        }
    }
}
