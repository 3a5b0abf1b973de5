//! Batched evaluation over slices of any length: the convenience layer over
//! a generated module's `batch` submodule (`Options::lanes` in symdyn-codegen).
//!
//! A batched function takes and returns structure-of-arrays values
//! (`[[f64; L]; DOF]` for a vector of `L` configurations); [`eval`] packs
//! `L` states of a slice at a time into that form, calls the function and
//! unpacks the results, padding the last, partial group with copies of its
//! last state (whose results are dropped). [`par_eval`] (feature `rayon`)
//! does the same over chunks on rayon's thread pool.
//!
//! ```
//! use symdyn_runtime::batch;
//! // A stand-in for a generated `robot::batch::fk`: lane-wise squares.
//! fn square(x: &[[f64; 4]; 2]) -> [[f64; 4]; 2] {
//!     x.map(|row| row.map(|v| v * v))
//! }
//! let states: Vec<[f64; 2]> = (0..7).map(|i| [i as f64, -1.0]).collect();
//! let mut out = vec![[0.0; 2]; states.len()];
//! batch::eval::<4, _, _>(&states, &mut out, |x| square(x));
//! assert_eq!(out[6], [36.0, 1.0]);
//! ```
//!
//! The same with a generated module (three arguments, one result):
//! `batch::eval::<4, _, _>(&states, &mut tau, |(q, qd, qdd)| ur5e_lanes::batch::inverse_dynamics(q, qd, qdd))`
//! with `states: &[([f64; 6], [f64; 6], [f64; 6])]`.

/// A value that packs into lanes: `f64` into `[f64; L]`, arrays element by
/// element (`[f64; N]` into `[[f64; L]; N]`, matrices likewise) and tuples
/// member by member, which is the structure-of-arrays form of generated
/// batched functions.
pub trait Lanes<const L: usize>: Copy {
    /// The structure-of-arrays form of `L` values.
    type Packed: Copy;
    /// Lane `k` of the result is `values[k]`.
    fn pack(values: &[Self; L]) -> Self::Packed;
    /// The values of the lanes of `packed`.
    fn unpack(packed: &Self::Packed) -> [Self; L];
}

impl<const L: usize> Lanes<L> for f64 {
    type Packed = [f64; L];
    #[inline]
    fn pack(values: &[f64; L]) -> [f64; L] {
        *values
    }
    #[inline]
    fn unpack(packed: &[f64; L]) -> [f64; L] {
        *packed
    }
}

impl<const L: usize, const N: usize, T: Lanes<L>> Lanes<L> for [T; N] {
    type Packed = [T::Packed; N];
    #[inline]
    fn pack(values: &[[T; N]; L]) -> Self::Packed {
        core::array::from_fn(|i| T::pack(&core::array::from_fn(|k| values[k][i])))
    }
    #[inline]
    fn unpack(packed: &Self::Packed) -> [[T; N]; L] {
        let parts: [[T; L]; N] = core::array::from_fn(|i| T::unpack(&packed[i]));
        core::array::from_fn(|k| core::array::from_fn(|i| parts[i][k]))
    }
}

macro_rules! tuple_lanes {
    ($($t:ident $i:tt),*) => {
        impl<const L: usize, $($t: Lanes<L>),*> Lanes<L> for ($($t,)*) {
            type Packed = ($($t::Packed,)*);
            #[inline]
            fn pack(values: &[Self; L]) -> Self::Packed {
                ($($t::pack(&core::array::from_fn(|k| values[k].$i)),)*)
            }
            #[inline]
            fn unpack(packed: &Self::Packed) -> [Self; L] {
                let parts = ($($t::unpack(&packed.$i),)*);
                core::array::from_fn(|k| ($(parts.$i[k],)*))
            }
        }
    };
}
tuple_lanes!(A 0);
tuple_lanes!(A 0, B 1);
tuple_lanes!(A 0, B 1, C 2);
tuple_lanes!(A 0, B 1, C 2, D 3);

/// `out[i] = f(states[i])` for every state, `L` at a time through the
/// batched function `f`; a last, partial group is padded with copies of its
/// last state.
///
/// # Panics
/// If `out` and `states` differ in length.
pub fn eval<const L: usize, S: Lanes<L>, O: Lanes<L>>(
    states: &[S],
    out: &mut [O],
    f: impl Fn(&S::Packed) -> O::Packed,
) {
    assert_eq!(
        states.len(),
        out.len(),
        "batch::eval: {} states but room for {} results",
        states.len(),
        out.len()
    );
    let mut groups = states.chunks_exact(L);
    let mut outs = out.chunks_exact_mut(L);
    for (s, o) in (&mut groups).zip(&mut outs) {
        let s: &[S; L] = s.try_into().expect("chunks of L");
        o.copy_from_slice(&O::unpack(&f(&S::pack(s))));
    }
    let (rest, rest_out) = (groups.remainder(), outs.into_remainder());
    if let Some(&last) = rest.last() {
        let padded: [S; L] = core::array::from_fn(|k| *rest.get(k).unwrap_or(&last));
        let results = O::unpack(&f(&S::pack(&padded)));
        rest_out.copy_from_slice(&results[..rest.len()]);
    }
}

/// States per rayon task in [`par_eval`]: enough to amortise a task
/// (a few microseconds of work even for FK), few enough to balance.
#[cfg(feature = "rayon")]
pub const PAR_CHUNK: usize = 512;

/// [`eval`] over chunks of [`PAR_CHUNK`] states on rayon's thread pool.
///
/// # Panics
/// If `out` and `states` differ in length.
#[cfg(feature = "rayon")]
pub fn par_eval<const L: usize, S, O, F>(states: &[S], out: &mut [O], f: F)
where
    S: Lanes<L> + Sync,
    O: Lanes<L> + Send,
    F: Fn(&S::Packed) -> O::Packed + Sync,
{
    use rayon::prelude::*;
    assert_eq!(
        states.len(),
        out.len(),
        "batch::par_eval: {} states but room for {} results",
        states.len(),
        out.len()
    );
    states
        .par_chunks(PAR_CHUNK)
        .zip(out.par_chunks_mut(PAR_CHUNK))
        .for_each(|(s, o)| eval::<L, S, O>(s, o, &f));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A batched function of the generated kind: lane-wise, two arguments,
    /// a tuple of a matrix and a scalar.
    fn f(x: &([[f64; 4]; 3], [[f64; 4]; 3])) -> ([[[f64; 4]; 2]; 2], [f64; 4]) {
        let (a, b) = x;
        let m = core::array::from_fn(|i| {
            core::array::from_fn(|j| core::array::from_fn(|k| a[i][k] * b[j][k] + a[2][k]))
        });
        (m, core::array::from_fn(|k| a[0][k] - b[2][k]))
    }

    fn scalar(a: &[f64; 3], b: &[f64; 3]) -> ([[f64; 2]; 2], f64) {
        let m = core::array::from_fn(|i| core::array::from_fn(|j| a[i] * b[j] + a[2]));
        (m, a[0] - b[2])
    }

    #[test]
    fn every_length_gives_the_scalar_results_in_order() {
        for n in 0..13 {
            let states: Vec<([f64; 3], [f64; 3])> = (0..n)
                .map(|i| {
                    let x = i as f64;
                    ([x, 2.0 * x, -x], [1.0, x * x, 0.5 - x])
                })
                .collect();
            let mut out = vec![([[0.0; 2]; 2], 0.0); n];
            eval::<4, _, _>(&states, &mut out, f);
            for (s, o) in states.iter().zip(&out) {
                assert_eq!(*o, scalar(&s.0, &s.1));
            }
        }
    }

    #[test]
    fn pack_and_unpack_are_inverse() {
        let v: [[[f64; 2]; 3]; 4] = core::array::from_fn(|k| {
            core::array::from_fn(|i| core::array::from_fn(|j| (100 * k + 10 * i + j) as f64))
        });
        let p = <[[f64; 2]; 3] as Lanes<4>>::pack(&v);
        assert_eq!(p[2][1][3], 321.0);
        assert_eq!(<[[f64; 2]; 3] as Lanes<4>>::unpack(&p), v);
    }

    #[cfg(feature = "rayon")]
    #[test]
    fn parallel_chunks_agree_with_the_sequential_loop() {
        let n = 3 * PAR_CHUNK + 5;
        let states: Vec<([f64; 3], [f64; 3])> = (0..n)
            .map(|i| ([i as f64, 1.0, 2.0], [0.5, -(i as f64), 3.0]))
            .collect();
        let mut seq = vec![([[0.0; 2]; 2], 0.0); n];
        let mut par = seq.clone();
        eval::<4, _, _>(&states, &mut seq, f);
        par_eval::<4, _, _, _>(&states, &mut par, f);
        assert_eq!(seq, par);
    }
}
