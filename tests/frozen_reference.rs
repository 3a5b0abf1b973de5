//! The runtime's kinematics, RNEA, CRBA, energies and body-level Coriolis matrix (one source with the generator,
//! `symdyn_algorithms`) against the frozen f64 implementations they replaced
//! (`tests/frozen`), which share no code with them: random chains and trees
//! with fixed and prismatic joints and rotated inertias, random floating
//! bases, and the bundled robots.
//!
//! Tolerance 1e-10 relative: the same quantities by the same mathematics in
//! a different order of rounding (each about 1e-15 relative).

mod frozen;

use nalgebra::{SMatrix, SVector, Vector3};
use rand::Rng;
use symdyn_runtime::testing::{
    RandomRobotSpec, random_configuration, random_floating_model, random_model, rng,
};
use symdyn_runtime::{Base, Model, dispatch_dof, dispatch_floating, floating};

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Every function on `states` random states of `model`; returns the worst
/// relative disagreement per function.
fn compare<const NQ: usize, const NV: usize>(model: &Model, seed: u64, states: usize) -> [f64; 6] {
    let mut r = rng(seed);
    let gravity = Vector3::new(0.3, -0.2, -9.81);
    let mut worst = [0.0f64; 6];
    for _ in 0..states {
        let q = SVector::<f64, NQ>::from_column_slice(&random_configuration(&mut r, model, 2.0));
        let v = SVector::<f64, NV>::from_fn(|_, _| r.random_range(-2.0..2.0));
        let a = SVector::<f64, NV>::from_fn(|_, _| r.random_range(-5.0..5.0));
        for link in &model.links {
            let x = floating::fk::<NQ, NV>(model, link, &q);
            let y = frozen::fk::<NQ, NV>(model, link, &q);
            let flat = |t: &symdyn_runtime::RigidTransform| {
                t.to_homogeneous().into_iter().flatten().collect::<Vec<_>>()
            };
            worst[0] = worst[0].max(rel(&flat(&x), &flat(&y)));
            let (_, jx) = floating::fk_jacobian::<NQ, NV>(model, link, &q);
            let (_, jy) = frozen::fk_jacobian::<NQ, NV>(model, link, &q);
            worst[1] = worst[1].max(rel(jx.as_slice(), jy.as_slice()));
        }
        let tx = floating::rnea::<NQ, NV>(model, &gravity, &q, &v, &a);
        let ty = frozen::rnea::<NQ, NV>(model, &gravity, &q, &v, &a);
        worst[2] = worst[2].max(rel(tx.as_slice(), ty.as_slice()));
        let mx: SMatrix<f64, NV, NV> = floating::crba::<NQ, NV>(model, &q);
        let my = frozen::crba::<NQ, NV>(model, &q);
        worst[3] = worst[3].max(rel(mx.as_slice(), my.as_slice()));
        let ex = [
            floating::kinetic_energy::<NQ, NV>(model, &q, &v),
            floating::potential_energy::<NQ, NV>(model, &gravity, &q),
        ];
        let ey = [
            frozen::kinetic_energy::<NQ, NV>(model, &q, &v),
            frozen::potential_energy::<NQ, NV>(model, &gravity, &q),
        ];
        worst[4] = worst[4].max(rel(&ex, &ey));
        let cx = floating::coriolis_matrix::<NQ, NV>(model, &q, &v);
        let cy = frozen::coriolis_matrix::<NQ, NV>(model, &q, &v);
        worst[5] = worst[5].max(rel(cx.as_slice(), cy.as_slice()));
    }
    worst
}

fn compare_fixed<const N: usize>(model: &Model, seed: u64) -> [f64; 6] {
    compare::<N, N>(model, seed, 20)
}

fn compare_floating<const NQ: usize, const NV: usize>(model: &Model, seed: u64) -> [f64; 6] {
    compare::<NQ, NV>(model, seed, 20)
}

fn assert_close(what: &str, worst: [f64; 6]) {
    for (name, w) in ["fk", "jacobian", "rnea", "crba", "energy", "coriolis"]
        .iter()
        .zip(worst)
    {
        assert!(
            w < 1e-10,
            "{what}: {name} differs from the frozen reference by {w:e}"
        );
    }
}

#[test]
fn random_fixed_base_trees_agree_with_the_frozen_reference() {
    let mut r = rng(26);
    for dof in 1..=8 {
        for spec in [RandomRobotSpec::chain(dof), RandomRobotSpec::tree(dof)] {
            let model = random_model(&mut r, &spec);
            let worst = dispatch_dof!(dof, compare_fixed::<N>(&model, dof as u64));
            assert_close(&format!("{dof}-DoF {:?}", spec.topology), worst);
        }
    }
}

#[test]
fn random_floating_bases_agree_with_the_frozen_reference() {
    let mut r = rng(27);
    for joints in 1..=6 {
        for spec in [
            RandomRobotSpec::chain(joints),
            RandomRobotSpec::tree(joints),
        ] {
            let model = random_floating_model(&mut r, &spec);
            let worst =
                dispatch_floating!(joints, compare_floating::<NQ, NV>(&model, joints as u64));
            assert_close(
                &format!("floating {joints}-joint {:?}", spec.topology),
                worst,
            );
        }
    }
}

#[test]
fn bundled_robots_agree_with_the_frozen_reference() {
    for name in ["ur5e", "panda", "awkward", "hobby5", "planar2r"] {
        let (file, text) = symdyn_generated::bundled_urdf(name).unwrap();
        let model = Model::from_urdf_str(text, file).unwrap();
        let dof = model.nv();
        let worst = dispatch_dof!(dof, compare_fixed::<N>(&model, 5));
        assert_close(name, worst);
    }
    let (file, text) = symdyn_generated::bundled_urdf("quadruped").unwrap();
    let model = Model::from_urdf_str_with_base(text, file, Base::Floating).unwrap();
    assert_close("floating quadruped", compare::<19, 18>(&model, 6, 20));
}
