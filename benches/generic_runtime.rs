//! The generic runtime over a `Model` (kinematics, RNEA, CRBA, forward
//! dynamics, energy): the numeric path of the algorithms the generator also
//! lowers. Fixed-base UR5e and Panda, and the quadruped on a free-flyer.
//!
//! `cargo bench -p symdyn-benches --bench generic_runtime`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{SVector, Vector3};
use symdyn_runtime::{Base, Model, floating};

const UR5E: &str = include_str!("../generated/robots/ur5e.urdf");
const PANDA: &str = include_str!("../generated/robots/panda.urdf");
const QUADRUPED: &str = include_str!("../generated/robots/quadruped.urdf");

fn state<const NQ: usize, const NV: usize>()
-> (SVector<f64, NQ>, SVector<f64, NV>, SVector<f64, NV>) {
    // Fixed, irregular values; a unit quaternion where a free-flyer has one.
    let mut q = SVector::<f64, NQ>::from_fn(|i, _| 0.3 + 0.37 * i as f64);
    if NQ == NV + 1 {
        let n = (0.1f64 * 0.1 + 0.2 * 0.2 + 0.3 * 0.3 + 0.9 * 0.9).sqrt();
        for (k, x) in [0.1, 0.2, 0.3, 0.9].into_iter().enumerate() {
            q[3 + k] = x / n;
        }
    }
    let v = SVector::<f64, NV>::from_fn(|i, _| 0.5 - 0.21 * i as f64);
    let a = SVector::<f64, NV>::from_fn(|i, _| -1.0 + 0.33 * i as f64);
    (q, v, a)
}

fn bench_model<const NQ: usize, const NV: usize>(
    c: &mut Criterion,
    name: &str,
    model: &Model,
    tip: &str,
) {
    let gravity = Vector3::new(0.0, 0.0, -9.81);
    let link = model.link(tip).unwrap();
    let (q, v, a) = state::<NQ, NV>();
    let mut g = c.benchmark_group(format!("generic/{name}"));
    g.bench_function("fk_jacobian", |b| {
        b.iter(|| floating::fk_jacobian::<NQ, NV>(model, link, black_box(&q)))
    });
    g.bench_function("rnea", |b| {
        b.iter(|| {
            floating::rnea::<NQ, NV>(model, &gravity, black_box(&q), black_box(&v), black_box(&a))
        })
    });
    g.bench_function("crba", |b| {
        b.iter(|| floating::crba::<NQ, NV>(model, black_box(&q)))
    });
    g.bench_function("forward_dynamics", |b| {
        b.iter(|| {
            floating::forward_dynamics::<NQ, NV>(
                model,
                &gravity,
                black_box(&q),
                black_box(&v),
                black_box(&a),
            )
        })
    });
    g.bench_function("kinetic_energy", |b| {
        b.iter(|| floating::kinetic_energy::<NQ, NV>(model, black_box(&q), black_box(&v)))
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    let ur5e = Model::from_urdf_str(UR5E, "ur5e.urdf").unwrap();
    bench_model::<6, 6>(c, "ur5e", &ur5e, "tool0");
    let panda = Model::from_urdf_str(PANDA, "panda.urdf").unwrap();
    bench_model::<7, 7>(c, "panda", &panda, "panda_link8");
    let quadruped =
        Model::from_urdf_str_with_base(QUADRUPED, "quadruped.urdf", Base::Floating).unwrap();
    bench_model::<19, 18>(c, "quadruped_floating", &quadruped, "FR_foot");
}

criterion_group!(generic_runtime, benches);
criterion_main!(generic_runtime);
