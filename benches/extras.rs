//! What the optional functions cost against the functions they extend, side
//! by side in one run (criterion): on the UR5e and the Panda, the parametric
//! ID (`inverse_dynamics_with(PARAMS, ..)`) and the regressor against the
//! constant-folded ID and the generic runtime's RNE; the ID and FD
//! derivatives against ID and FD and against central finite differences of
//! the generated ID (2·2n calls), the naive choice, and against the generic
//! runtime's analytical derivatives (`rnea_derivatives`).
//!
//! `cargo bench -p symdyn-benches --bench extras`.

use std::hint::black_box;
use std::time::Duration;

use criterion::Criterion;
use symdyn::runtime::rnea_derivatives::rnea_derivatives;
use symdyn::runtime::{Dynamics, GenericRobot, JointVector, Model};

// Whole modules are included; a bench uses a few functions of each.
#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod ur5e {
    include!(concat!(env!("OUT_DIR"), "/ur5e_extras.rs"));
}
#[allow(dead_code, clippy::all, clippy::pedantic, clippy::nursery)]
mod panda {
    include!(concat!(env!("OUT_DIR"), "/panda_extras.rs"));
}

macro_rules! robot_benches {
    ($c:expr, $m:ident, $n:literal, $urdf:literal) => {{
        let q: [f64; $n] = core::array::from_fn(|i| 0.3 - 0.17 * i as f64);
        let qd: [f64; $n] = core::array::from_fn(|i| 0.2 + 0.05 * i as f64);
        let qdd: [f64; $n] = core::array::from_fn(|i| -0.4 + 0.1 * i as f64);
        let tau: [f64; $n] = $m::inverse_dynamics(&q, &qd, &qdd);
        let model = Model::from_urdf_file(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../generated/robots/",
            $urdf
        ))
        .unwrap();
        let generic = GenericRobot::<$n>::new(model, None).unwrap();
        let (gq, gqd, gqdd) = (
            JointVector::<$n>::from(q),
            JointVector::<$n>::from(qd),
            JointVector::<$n>::from(qdd),
        );
        let mut g = $c.benchmark_group(concat!("extras/", stringify!($m)));
        g.bench_function("inverse_dynamics", |b| {
            b.iter(|| $m::inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
        g.bench_function("inverse_dynamics_with", |b| {
            b.iter(|| {
                $m::inverse_dynamics_with(
                    black_box(&$m::PARAMS),
                    black_box(&q),
                    black_box(&qd),
                    black_box(&qdd),
                )
            })
        });
        g.bench_function("regressor", |b| {
            b.iter(|| $m::regressor(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
        g.bench_function("generic_rnea", |b| {
            b.iter(|| generic.inverse_dynamics(black_box(&gq), black_box(&gqd), black_box(&gqdd)))
        });
        g.bench_function("inverse_dynamics_derivatives", |b| {
            b.iter(|| {
                $m::inverse_dynamics_derivatives(black_box(&q), black_box(&qd), black_box(&qdd))
            })
        });
        let gravity = generic.gravity_vector();
        g.bench_function("generic_rnea_derivatives", |b| {
            b.iter(|| {
                rnea_derivatives(
                    generic.model(),
                    &gravity,
                    black_box(&gq),
                    black_box(&gqd),
                    black_box(&gqdd),
                )
            })
        });
        g.bench_function("finite_differences_of_inverse_dynamics", |b| {
            b.iter(|| {
                let h = 1e-6;
                let mut out = [[[0.0f64; $n]; $n]; 2];
                for j in 0..$n {
                    let (mut qp, mut qm) = (q, q);
                    qp[j] += h;
                    qm[j] -= h;
                    let (tp, tm) = (
                        $m::inverse_dynamics(black_box(&qp), &qd, &qdd),
                        $m::inverse_dynamics(black_box(&qm), &qd, &qdd),
                    );
                    let (mut vp, mut vm) = (qd, qd);
                    vp[j] += h;
                    vm[j] -= h;
                    let (sp, sm) = (
                        $m::inverse_dynamics(&q, black_box(&vp), &qdd),
                        $m::inverse_dynamics(&q, black_box(&vm), &qdd),
                    );
                    for i in 0..$n {
                        out[0][i][j] = (tp[i] - tm[i]) / (2.0 * h);
                        out[1][i][j] = (sp[i] - sm[i]) / (2.0 * h);
                    }
                }
                out
            })
        });
        g.bench_function("forward_dynamics", |b| {
            b.iter(|| $m::forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)))
        });
        g.bench_function("forward_dynamics_derivatives", |b| {
            b.iter(|| {
                $m::forward_dynamics_derivatives(black_box(&q), black_box(&qd), black_box(&tau))
            })
        });
        // The bulk of ∂FD's work as two calls: when the two functions' code
        // together outgrows the L1 instruction cache this costs more than the
        // sum of the two rows above (BENCHMARKS.md, "Code size").
        g.bench_function("forward_dynamics_then_inverse_dynamics_derivatives", |b| {
            b.iter(|| {
                let qdd = $m::forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau));
                $m::inverse_dynamics_derivatives(black_box(&q), black_box(&qd), &qdd)
            })
        });
        g.finish();
    }};
}

fn main() {
    let mut c = Criterion::default()
        .sample_size(40)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .configure_from_args();
    robot_benches!(c, ur5e, 6, "ur5e.urdf");
    robot_benches!(c, panda, 7, "panda.urdf");
    c.final_summary();
}
