//! The analytical derivatives of inverse dynamics (`rnea_derivatives`, the
//! RSS 2018 recursions) against central differences of the generic RNEA, on
//! random chains and trees (revolute, continuous and prismatic joints, fixed
//! joints, rotated inertia frames), and `τ`, `M` against `rnea` and `crba`.

use std::f64::consts::PI;

use nalgebra::Vector3;
use symdyn_runtime::rnea_derivatives::rnea_derivatives;
use symdyn_runtime::testing::{RandomRobotSpec, random_model, random_vector, rng};
use symdyn_runtime::{JointVector, Model, crba, dispatch_dof, rnea};

/// Central differences with step `h = 1e-5`: the truncation error is
/// `h²/6 |τ'''|` ≈ 2e-11 for third derivatives of order 1e2 (metre-scale,
/// kilogram-scale trees at |q̇| ≤ 2), the rounding error `ε |τ| / h` ≈
/// 2e-16 · 1e2 / 1e-5 = 2e-9; a bound of 1e-7 relative to the derivatives'
/// size leaves a margin of 50 over both.
fn check<const N: usize>(model: &Model, seed: u64) {
    let mut r = rng(seed);
    let g = Vector3::new(0.3, -0.2, -9.81);
    for _ in 0..8 {
        let q: JointVector<N> = random_vector(&mut r, PI);
        let qd: JointVector<N> = random_vector(&mut r, 2.0);
        let qdd: JointVector<N> = random_vector(&mut r, 3.0);
        let d = rnea_derivatives(model, &g, &q, &qd, &qdd);
        let tau = rnea(model, &g, &q, &qd, &qdd);
        assert!((d.tau - tau).norm() <= 1e-12 * (1.0 + tau.norm()));
        let m = crba(model, &q);
        assert!((d.mass_matrix - m).norm() <= 1e-12 * (1.0 + m.norm()));
        let scale = 1.0 + d.dtau_dq.norm() + d.dtau_dqd.norm();
        let h = 1e-5;
        for j in 0..N {
            let mut e = JointVector::<N>::zeros();
            e[j] = h;
            let dq = (rnea(model, &g, &(q + e), &qd, &qdd) - rnea(model, &g, &(q - e), &qd, &qdd))
                / (2.0 * h);
            let dqd = (rnea(model, &g, &q, &(qd + e), &qdd) - rnea(model, &g, &q, &(qd - e), &qdd))
                / (2.0 * h);
            let eq = (d.dtau_dq.column(j) - dq).norm();
            let eqd = (d.dtau_dqd.column(j) - dqd).norm();
            assert!(
                eq <= 1e-7 * scale,
                "∂τ/∂q column {j}: error {eq:e}, scale {scale}"
            );
            assert!(
                eqd <= 1e-7 * scale,
                "∂τ/∂q̇ column {j}: error {eqd:e}, scale {scale}"
            );
        }
    }
}

#[test]
fn match_central_differences_on_random_chains_and_trees() {
    let mut r = rng(2018);
    for dof in 1..=8 {
        for spec in [RandomRobotSpec::chain(dof), RandomRobotSpec::tree(dof)] {
            let model = random_model(&mut r, &spec);
            let seed = dof as u64;
            dispatch_dof!(dof, check::<N>(&model, seed));
        }
    }
}
