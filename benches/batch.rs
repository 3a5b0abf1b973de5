//! Batched evaluation, per state, side by side in one run:
//! the scalar generated functions against their 4-lane (`symdyn::generated::*_lanes`)
//! and 8-lane (`benches/build.rs`) batched forms, for FK, Jacobian, M, g, ID
//! and FD on the UR5e and the Panda; the UR5e's 4 lanes also expressed with
//! the `wide` crate; and `runtime::batch` over 1e5 states, sequential and on
//! a 2-thread rayon pool, against scalar calls (sequential and rayon).
//!
//! Every iteration evaluates `STATES` states (already in structure-of-arrays
//! form for the bare batched functions): criterion's time / `STATES` is the
//! time per state, and its throughput is states per second.
//!
//! `cargo bench -p symdyn-benches --bench batch` (default target: SSE2), and
//! `RUSTFLAGS="-C target-cpu=native" cargo bench -p symdyn-benches --bench batch`
//! for this machine's AVX-512 (BENCHMARKS.md has both).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput};
use symdyn::generated::{panda, panda_lanes, ur5e, ur5e_lanes};
use symdyn::runtime::batch;

#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod ur5e_l8 {
    include!(concat!(env!("OUT_DIR"), "/ur5e_l8.rs"));
}
#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod panda_l8 {
    include!(concat!(env!("OUT_DIR"), "/panda_l8.rs"));
}
#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod ur5e_wide {
    include!(concat!(env!("OUT_DIR"), "/ur5e_wide.rs"));
}

/// States per criterion iteration: 8 KiB–30 KiB of inputs, in L1.
const STATES: usize = 128;

/// Deterministic states in joint-like ranges.
fn states<const N: usize>(n: usize, scale: f64, seed: usize) -> Vec<[f64; N]> {
    (0..n)
        .map(|i| {
            core::array::from_fn(|j| {
                let x = ((i * 7919 + j * 104_729 + seed * 31) % 1000) as f64 / 1000.0;
                scale * (2.0 * x - 1.0)
            })
        })
        .collect()
}

/// `xs` in groups of `L` lanes: `[[f64; L]; N]` per group.
fn packed<const N: usize, const L: usize>(xs: &[[f64; N]]) -> Vec<[[f64; L]; N]> {
    xs.chunks_exact(L)
        .map(|c| core::array::from_fn(|i| core::array::from_fn(|k| c[k][i])))
        .collect()
}

/// Scalar, 4-lane and 8-lane (and optionally `wide`) of one function.
macro_rules! variants {
    ($g:expr, $m:ident, $m4:ident, $m8:ident, $wide:tt, $f:ident($($a:ident),*)) => {{
        let mut g = $g;
        g.bench_function(concat!(stringify!($f), "/scalar"), |b| {
            b.iter(|| {
                for k in 0..STATES {
                    black_box($m::$f($(black_box(&$a.scalar[k])),*));
                }
            })
        });
        g.bench_function(concat!(stringify!($f), "/lanes4"), |b| {
            b.iter(|| {
                for k in 0..STATES / 4 {
                    black_box($m4::batch::$f($(black_box(&$a.l4[k])),*));
                }
            })
        });
        g.bench_function(concat!(stringify!($f), "/lanes8"), |b| {
            b.iter(|| {
                for k in 0..STATES / 8 {
                    black_box($m8::batch::$f($(black_box(&$a.l8[k])),*));
                }
            })
        });
        variants!(@wide g, $wide, $f($($a),*));
        g
    }};
    (@wide $g:ident, none, $f:ident($($a:ident),*)) => {};
    (@wide $g:ident, $w:ident, $f:ident($($a:ident),*)) => {
        $g.bench_function(concat!(stringify!($f), "/wide4"), |b| {
            b.iter(|| {
                for k in 0..STATES / 4 {
                    black_box($w::batch::$f($(black_box(&$a.l4[k])),*));
                }
            })
        });
    };
}

/// One argument in the three forms.
struct Input<const N: usize> {
    scalar: Vec<[f64; N]>,
    l4: Vec<[[f64; 4]; N]>,
    l8: Vec<[[f64; 8]; N]>,
}

fn input<const N: usize>(scale: f64, seed: usize) -> Input<N> {
    let scalar = states::<N>(STATES, scale, seed);
    Input {
        l4: packed(&scalar),
        l8: packed(&scalar),
        scalar,
    }
}

macro_rules! robot {
    ($c:expr, $m:ident, $m4:ident, $m8:ident, $wide:tt) => {{
        const N: usize = $m::DOF;
        let q = input::<N>(3.0, 1);
        let qd = input::<N>(2.0, 2);
        let qdd = input::<N>(5.0, 3);
        let tau = input::<N>(20.0, 4);
        let mut g = $c.benchmark_group(concat!("batch/", stringify!($m)));
        g.throughput(Throughput::Elements(STATES as u64));
        let g = variants!(g, $m, $m4, $m8, $wide, fk(q));
        let g = variants!(g, $m, $m4, $m8, $wide, jacobian(q));
        let g = variants!(g, $m, $m4, $m8, $wide, mass_matrix(q));
        let g = variants!(g, $m, $m4, $m8, $wide, gravity(q));
        let g = variants!(g, $m, $m4, $m8, $wide, inverse_dynamics(q, qd, qdd));
        let g = variants!(g, $m, $m4, $m8, $wide, forward_dynamics(q, qd, tau));
        g.finish();
    }};
}

/// The runtime layer over 1e5 UR5e states: ID sequential and on 2 threads.
fn slices(c: &mut Criterion) {
    const N: usize = ur5e::DOF;
    const COUNT: usize = 100_000;
    let q = states::<N>(COUNT, 3.0, 1);
    let qd = states::<N>(COUNT, 2.0, 2);
    let qdd = states::<N>(COUNT, 5.0, 3);
    let s: Vec<([f64; N], [f64; N], [f64; N])> =
        (0..COUNT).map(|i| (q[i], qd[i], qdd[i])).collect();
    let mut out = vec![[0.0; N]; COUNT];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("a pool");
    let mut g = c.benchmark_group("batch_slice/ur5e/inverse_dynamics_1e5");
    g.throughput(Throughput::Elements(COUNT as u64));
    g.bench_function("scalar", |b| {
        b.iter(|| {
            for (o, (q, qd, qdd)) in out.iter_mut().zip(&s) {
                *o = ur5e::inverse_dynamics(q, qd, qdd);
            }
            black_box(&out);
        })
    });
    g.bench_function("scalar_rayon2", |b| {
        use rayon::prelude::*;
        b.iter(|| {
            pool.install(|| {
                out.par_iter_mut()
                    .zip(&s)
                    .for_each(|(o, (q, qd, qdd))| *o = ur5e::inverse_dynamics(q, qd, qdd))
            });
            black_box(&out);
        })
    });
    g.bench_function("eval_lanes4", |b| {
        b.iter(|| {
            batch::eval::<4, _, _>(&s, &mut out, |(q, qd, qdd)| {
                ur5e_lanes::batch::inverse_dynamics(q, qd, qdd)
            });
            black_box(&out);
        })
    });
    g.bench_function("par_eval_lanes4_rayon2", |b| {
        b.iter(|| {
            pool.install(|| {
                batch::par_eval::<4, _, _, _>(&s, &mut out, |(q, qd, qdd)| {
                    ur5e_lanes::batch::inverse_dynamics(q, qd, qdd)
                })
            });
            black_box(&out);
        })
    });
    g.bench_function("par_eval_lanes8_rayon2", |b| {
        b.iter(|| {
            pool.install(|| {
                batch::par_eval::<8, _, _, _>(&s, &mut out, |(q, qd, qdd)| {
                    ur5e_l8::batch::inverse_dynamics(q, qd, qdd)
                })
            });
            black_box(&out);
        })
    });
    g.finish();
}

fn main() {
    // The `wide` form computes the same bits (it is the same operations).
    let q = input::<6>(3.0, 1);
    let qd = input::<6>(2.0, 2);
    let a = ur5e_lanes::batch::inverse_dynamics(&q.l4[0], &qd.l4[0], &q.l4[1]);
    let b = ur5e_wide::batch::inverse_dynamics(&q.l4[0], &qd.l4[0], &q.l4[1]);
    assert_eq!(a, b, "the wide variant differs");
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30)
        .configure_from_args();
    robot!(c, ur5e, ur5e_lanes, ur5e_l8, ur5e_wide);
    robot!(c, panda, panda_lanes, panda_l8, none);
    slices(&mut c);
    c.final_summary();
}
