//! Lane-for-lane comparison of batched and scalar results, shared by
//! tests/batch.rs and the harness it compiles with rustc (which includes this
//! file as text, so it uses nothing but `std`).
#![allow(dead_code)]

/// Flattens a result (nested arrays, tuples of them, or a scalar) row-major.
pub trait Flat {
    fn flat(&self, out: &mut Vec<f64>);
}
impl Flat for f64 {
    fn flat(&self, out: &mut Vec<f64>) {
        out.push(*self);
    }
}
impl<T: Flat, const N: usize> Flat for [T; N] {
    fn flat(&self, out: &mut Vec<f64>) {
        for x in self {
            x.flat(out);
        }
    }
}
impl<A: Flat, B: Flat> Flat for (A, B) {
    fn flat(&self, out: &mut Vec<f64>) {
        self.0.flat(out);
        self.1.flat(out);
    }
}
impl<A: Flat, B: Flat, C: Flat> Flat for (A, B, C) {
    fn flat(&self, out: &mut Vec<f64>) {
        self.0.flat(out);
        self.1.flat(out);
        self.2.flat(out);
    }
}

pub fn flat(x: &impl Flat) -> Vec<f64> {
    let mut v = Vec::new();
    x.flat(&mut v);
    v
}

/// A small deterministic generator (xorshift64*): the harness has no crates.
pub struct Rand(pub u64);
impl Rand {
    /// Uniform in [−s, s).
    pub fn sym(&mut self, s: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        s * (2.0 * u - 1.0)
    }
    /// `L` random vectors of length `N`, entries in [−s, s).
    pub fn lanes<const N: usize, const L: usize>(&mut self, s: f64) -> [[f64; N]; L] {
        std::array::from_fn(|_| std::array::from_fn(|_| self.sym(s)))
    }
}

/// Array of structures → structure of arrays.
pub fn soa<const N: usize, const L: usize>(x: &[[f64; N]; L]) -> [[f64; L]; N] {
    std::array::from_fn(|i| std::array::from_fn(|k| x[k][i]))
}

/// The same `f64`: equal bits, or both NaN.
pub fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Compares a batched result (lanes innermost) with the scalar results of
/// every lane; returns a description of the first difference.
pub fn compare(name: &str, batch: &[f64], scalar: &[Vec<f64>]) -> Result<(), String> {
    let lanes = scalar.len();
    for (k, s) in scalar.iter().enumerate() {
        if batch.len() != s.len() * lanes {
            return Err(format!(
                "{name}: {} batched values for {lanes} lanes of {}",
                batch.len(),
                s.len()
            ));
        }
        for (e, &want) in s.iter().enumerate() {
            let got = batch[e * lanes + k];
            if !same(got, want) {
                return Err(format!(
                    "{name}: lane {k}, element {e}: batched {got:e} ({:#x}), scalar {want:e} ({:#x})",
                    got.to_bits(),
                    want.to_bits()
                ));
            }
        }
    }
    Ok(())
}
