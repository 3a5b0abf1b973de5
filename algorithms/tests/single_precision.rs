//! The algorithms run in `f32` from the same source as in `f64`: random
//! chains and trees (prismatic and fixed joints, rotated inertias) and
//! floating bases, f32 against f64. A single-precision evaluation of an
//! O(n) recursion carries a relative error of a few n·2⁻²⁴ ≈ 1e-6; 1e-4
//! bounds it with room for the conditioning of the sums and fails on any
//! mistake in the f32 path (a wrong constant, a dropped term), which shows
//! at 1e-2 or more.

use nalgebra::Vector3;
use rand::Rng;
use symdyn_algorithms::{Heap, Inertia, Placements, crba::crba, rnea::rnea};
use symdyn_model::Model;
use symdyn_model::testing::{
    RandomRobotSpec, random_configuration, random_floating_model, random_model, rng,
};

fn evaluate<S: symdyn_algorithms::Scalar>(
    model: &Model,
    q: &[S],
    v: &[S],
    a: &[S],
) -> (Vec<S>, Vec<S>, Vec<S>) {
    let x = Placements::<S, Heap>::new(model, q);
    let inertia = |i: usize| Inertia::constant(&model.joints[i].inertia);
    let n = model.nv();
    let mut tau = vec![S::zero(); n];
    rnea::<S, Heap>(
        model,
        &x.local,
        inertia,
        v,
        a,
        &Vector3::new(0.0, 0.0, -9.81),
        &mut tau,
    );
    let mut m = vec![S::zero(); n * n];
    crba::<S, Heap>(model, &x.local, inertia, &mut m);
    let pose: Vec<S> = model
        .links
        .iter()
        .flat_map(|l| x.fk(l).into_iter().flatten())
        .collect();
    (tau, m, pose)
}

fn rel(a: &[f32], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (&x, y)| m.max((x as f64 - y).abs()))
        / scale
}

#[test]
fn f32_agrees_with_f64_on_random_robots() {
    let mut r = rng(32);
    let mut worst = [0.0f64; 3];
    for dof in 1..=8 {
        for (floating, spec) in [
            (false, RandomRobotSpec::chain(dof)),
            (false, RandomRobotSpec::tree(dof)),
            (true, RandomRobotSpec::tree(dof.min(6))),
        ] {
            let model = if floating {
                random_floating_model(&mut r, &spec)
            } else {
                random_model(&mut r, &spec)
            };
            for _ in 0..10 {
                let q = random_configuration(&mut r, &model, 2.0);
                let v: Vec<f64> = (0..model.nv()).map(|_| r.random_range(-2.0..2.0)).collect();
                let a: Vec<f64> = (0..model.nv()).map(|_| r.random_range(-5.0..5.0)).collect();
                let f32s = |x: &[f64]| x.iter().map(|&e| e as f32).collect::<Vec<f32>>();
                let (t64, m64, p64) = evaluate::<f64>(&model, &q, &v, &a);
                let (t32, m32, p32) = evaluate::<f32>(&model, &f32s(&q), &f32s(&v), &f32s(&a));
                for (w, e) in
                    worst
                        .iter_mut()
                        .zip([rel(&t32, &t64), rel(&m32, &m64), rel(&p32, &p64)])
                {
                    *w = w.max(e);
                }
            }
        }
    }
    for (name, w) in ["rnea", "crba", "fk"].iter().zip(worst) {
        assert!(w < 1e-4, "f32 {name} differs from f64 by {w:e} (relative)");
        // And it is really single precision, not f64 in disguise.
        assert!(
            w > 1e-9,
            "f32 {name} agrees with f64 to {w:e}: not computed in f32?"
        );
    }
}
