//! Single against double precision, per state, side by side in one run, on
//! the UR5e: the scalar functions of `symdyn::generated::ur5e` (f64) and
//! `ur5e_f32` (f32), and their batched forms: 4 and 8 lanes of f64
//! (`ur5e_lanes`, and `ur5e_l8` of `benches/build.rs`) against 8 lanes of
//! f32 (`ur5e_f32::batch`), for FK, Jacobian, M, g, ID and FD.
//!
//! Every iteration evaluates `STATES` states: criterion's throughput is
//! states per second. The same states in both precisions (f32 rounded from
//! the f64 ones).
//!
//! `cargo bench -p symdyn-benches --bench single_precision` (default
//! target: SSE2, two f64 or four f32 per register), and
//! `RUSTFLAGS="-C target-cpu=native" cargo bench -p symdyn-benches --bench single_precision`
//! for the host's AVX2 (four f64 or eight f32 per register).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput};
use symdyn::generated::{ur5e, ur5e_f32, ur5e_lanes};

#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod ur5e_l8 {
    include!(concat!(env!("OUT_DIR"), "/ur5e_l8.rs"));
}

/// States per criterion iteration (a multiple of 8): inputs stay in L1.
const STATES: usize = 128;

/// Deterministic states in joint-like ranges.
fn states<const N: usize>(scale: f64, seed: usize) -> Vec<[f64; N]> {
    (0..STATES)
        .map(|i| {
            core::array::from_fn(|j| {
                let x = ((i * 7919 + j * 104_729 + seed * 31) % 1000) as f64 / 1000.0;
                scale * (2.0 * x - 1.0)
            })
        })
        .collect()
}

/// `xs` in groups of `L` lanes.
fn packed<T: Copy + Default, const N: usize, const L: usize>(xs: &[[T; N]]) -> Vec<[[T; L]; N]> {
    xs.chunks_exact(L)
        .map(|c| core::array::from_fn(|i| core::array::from_fn(|k| c[k][i])))
        .collect()
}

/// One argument in every form.
struct Input<const N: usize> {
    f64: Vec<[f64; N]>,
    f32: Vec<[f32; N]>,
    f64_l4: Vec<[[f64; 4]; N]>,
    f64_l8: Vec<[[f64; 8]; N]>,
    f32_l8: Vec<[[f32; 8]; N]>,
}

fn input<const N: usize>(scale: f64, seed: usize) -> Input<N> {
    let f64 = states::<N>(scale, seed);
    let f32: Vec<[f32; N]> = f64.iter().map(|s| s.map(|x| x as f32)).collect();
    Input {
        f64_l4: packed(&f64),
        f64_l8: packed(&f64),
        f32_l8: packed(&f32),
        f64,
        f32,
    }
}

macro_rules! variants {
    ($g:ident, $f:ident($($a:ident),*)) => {
        $g.bench_function(concat!(stringify!($f), "/f64"), |b| {
            b.iter(|| {
                for k in 0..STATES {
                    black_box(ur5e::$f($(black_box(&$a.f64[k])),*));
                }
            })
        });
        $g.bench_function(concat!(stringify!($f), "/f32"), |b| {
            b.iter(|| {
                for k in 0..STATES {
                    black_box(ur5e_f32::$f($(black_box(&$a.f32[k])),*));
                }
            })
        });
        $g.bench_function(concat!(stringify!($f), "/f64_lanes4"), |b| {
            b.iter(|| {
                for k in 0..STATES / 4 {
                    black_box(ur5e_lanes::batch::$f($(black_box(&$a.f64_l4[k])),*));
                }
            })
        });
        $g.bench_function(concat!(stringify!($f), "/f64_lanes8"), |b| {
            b.iter(|| {
                for k in 0..STATES / 8 {
                    black_box(ur5e_l8::batch::$f($(black_box(&$a.f64_l8[k])),*));
                }
            })
        });
        $g.bench_function(concat!(stringify!($f), "/f32_lanes8"), |b| {
            b.iter(|| {
                for k in 0..STATES / 8 {
                    black_box(ur5e_f32::batch::$f($(black_box(&$a.f32_l8[k])),*));
                }
            })
        });
    };
}

fn main() {
    const N: usize = ur5e::DOF;
    let q = input::<N>(3.0, 1);
    let qd = input::<N>(2.0, 2);
    let qdd = input::<N>(5.0, 3);
    let tau = input::<N>(20.0, 4);
    // The batched f32 functions are the scalar f32 ones lane by lane.
    let lanes = ur5e_f32::batch::inverse_dynamics(&qd.f32_l8[0], &q.f32_l8[1], &qdd.f32_l8[2]);
    for k in 0..8 {
        let one = ur5e_f32::inverse_dynamics(&qd.f32[k], &q.f32[8 + k], &qdd.f32[16 + k]);
        for (lane, scalar) in lanes.iter().zip(one) {
            assert_eq!(lane[k].to_bits(), scalar.to_bits(), "lane {k}");
        }
    }
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30)
        .configure_from_args();
    let mut g = c.benchmark_group("single_precision/ur5e");
    g.throughput(Throughput::Elements(STATES as u64));
    variants!(g, fk(q));
    variants!(g, jacobian(q));
    variants!(g, mass_matrix(q));
    variants!(g, gravity(q));
    variants!(g, inverse_dynamics(q, qd, qdd));
    variants!(g, forward_dynamics(q, qd, tau));
    g.finish();
    c.final_summary();
}
