//! The Coriolis matrix of Christoffel symbols and the Christoffel symbols
//! themselves, computed exactly by the recursive algorithm of Echeandia &
//! Wensing, "Numerical methods to compute the Coriolis matrix and Christoffel
//! symbols for rigid-body systems" (J. Comput. Nonlinear Dyn., 2021).
//!
//! The convention is the lecture's (README.md, "Conventions"): Christoffel
//! symbols of the first kind
//! `Γ_ijk = ½ (∂m_ij/∂q_k + ∂m_ik/∂q_j − ∂m_jk/∂q_i)`,
//! `C_ij = Σ_k Γ_ijk q̇_k`. Of the many `C` with `C q̇` equal to the velocity
//! torques, this is the only one with `Γ_ijk = Γ_ikj`; it also satisfies
//! `Ṁ = C + Cᵀ`, which passivity-based controllers rely on.
//!
//! # The algorithm
//! With `J_b` the spatial (inertial-frame) Jacobian of body `b`,
//! `C = Σ_b J_bᵀ (I_b J̇_b + B(I_b, v_b) J_b)` where `B` is
//! [`SpatialInertia::coriolis_factor`]. Column `j` of `J_b` is joint `j`'s
//! motion subspace `S_j` when `j` supports `b` and zero otherwise, and column
//! `j` of `J̇_b` is `Ṡ_j = v_j × S_j`. Grouping the bodies of each subtree into
//! composites `I^c_j = Σ_{b ⪰ j} I_b`, `B^c_j = Σ_{b ⪰ j} B_b`, for `i` an
//! ancestor of `j` (or `i = j`):
//!
//! - `C_ij = S_iᵀ (I^c_j Ṡ_j + B^c_j S_j)`,
//! - `C_ji = Ṡ_iᵀ (I^c_j S_j) + S_iᵀ (B^c_jᵀ S_j)`,
//!
//! and entries of joints on different branches are zero. The three forces in
//! brackets are formed once per joint `j` and carried up the tree, exactly
//! like the force of the CRBA: `O(N d)` for depth `d`, no differentiation, no
//! allocation. All quantities are kept in body coordinates; every term is a
//! frame-covariant spatial quantity, so the inertial-frame formulas hold there.

use nalgebra::Matrix6;

use crate::robot::{JointMatrix, JointVector};
use symdyn_model::{Force, Motion, SpatialInertia};
use symdyn_model::{Model, RigidTransform};

/// The Coriolis matrix `C(q, q̇)` with `C_ij = Σ_k Γ_ijk q̇_k` (Christoffel
/// symbols of the first kind), so that `τ = M q̈ + C q̇ + g` and `Ṁ = C + Cᵀ`.
///
/// Exact (no finite differences), linear in `q̇`; see the [module docs](self)
/// for the algorithm. No allocation.
///
/// # Panics
/// If `model.dof() != N`.
pub fn coriolis_matrix<const N: usize>(
    model: &Model,
    q: &JointVector<N>,
    qd: &JointVector<N>,
) -> JointMatrix<N> {
    assert_eq!(model.dof(), N, "model DoF does not match N");
    let x: [RigidTransform; N] = core::array::from_fn(|i| model.joints[i].transform(q.as_slice()));
    let s: [Motion; N] = core::array::from_fn(|i| model.joints[i].motion_subspace());
    let mut composite: [SpatialInertia; N] =
        core::array::from_fn(|i| SpatialInertia::from(&model.joints[i].inertia));
    let mut v = [Motion::zero(); N];
    let mut s_dot = [Motion::zero(); N];
    let mut b_composite = [Matrix6::<f64>::zeros(); N];

    // Forward pass: body velocities, the rates Ṡ_i of the joint axes as the
    // inertial frame sees them, and each body's own B(I_b, v_b).
    for i in 0..N {
        let v_parent = match model.joints[i].parent {
            Some(p) => x[i].inv_act_motion(&v[p]),
            None => Motion::zero(),
        };
        v[i] = v_parent + s[i] * qd[i];
        // S_i is fixed in body i, so it turns with body i's velocity.
        s_dot[i] = v[i].cross(&s[i]);
        b_composite[i] = composite[i].coriolis_factor(&v[i]);
    }

    let mut c = JointMatrix::<N>::zeros();
    // Backward pass; children follow parents, so the composites of joint j
    // are complete when j is reached.
    for j in (0..N).rev() {
        let sj = s[j].to_vector();
        // The forces whose pairings with S_i and Ṡ_i give row j and column j.
        let mut f1 = composite[j] * s_dot[j] + Force::from_vector(&(b_composite[j] * sj));
        let mut f2 = composite[j] * s[j];
        let mut f3 = Force::from_vector(&(b_composite[j].transpose() * sj));
        c[(j, j)] = s[j].dot(&f1);
        let mut i = j;
        while let Some(p) = model.joints[i].parent {
            // Forces move to the parent's coordinates; pairings are frame-free.
            f1 = x[i].act_force(&f1);
            f2 = x[i].act_force(&f2);
            f3 = x[i].act_force(&f3);
            i = p;
            c[(i, j)] = s[i].dot(&f1);
            c[(j, i)] = s_dot[i].dot(&f2) + s[i].dot(&f3);
        }
        if let Some(p) = model.joints[j].parent {
            let moved = x[j].act_inertia(&composite[j]);
            composite[p] += moved;
            // B maps motions to forces: it changes frame as Xᵀ B X.
            let xm = x[j].inv_act_matrix6();
            let moved_b = xm.transpose() * b_composite[j] * xm;
            b_composite[p] += moved_b;
        }
    }
    c
}

/// The Christoffel symbols of the first kind, `Γ[i][j][k] =
/// ½ (∂m_ij/∂q_k + ∂m_ik/∂q_j − ∂m_jk/∂q_i)`.
///
/// Since `C` is linear in `q̇`, `Γ[i][j][k]` is entry `(i, j)` of
/// [`coriolis_matrix`] at `q̇ = e_k`: `N` exact evaluations, `O(N² d)` in all.
/// The result is not symmetrised: `Γ_ijk = Γ_ikj` holds to rounding by
/// construction of the algorithm, and tests check exactly that.
///
/// The array takes `8 N³` bytes of stack (4 KiB at `N = 8`).
///
/// # Panics
/// If `model.dof() != N`.
pub fn christoffel<const N: usize>(model: &Model, q: &JointVector<N>) -> [[[f64; N]; N]; N] {
    let mut gamma = [[[0.0; N]; N]; N];
    for k in 0..N {
        let c = coriolis_matrix(
            model,
            q,
            &JointVector::<N>::from_fn(|i, _| f64::from(u8::from(i == k))),
        );
        for (i, row) in gamma.iter_mut().enumerate() {
            for (j, entry) in row.iter_mut().enumerate() {
                entry[k] = c[(i, j)];
            }
        }
    }
    gamma
}
