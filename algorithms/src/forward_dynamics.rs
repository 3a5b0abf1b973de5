//! Forward dynamics' solve, `q̈ = M⁻¹ (τ − b)`, by the sparse `Lᵀ D L`
//! factorisation of the mass matrix (Featherstone, RBDA §6.5). Ordered from
//! the leaves, it causes no fill-in on a tree: only entries between a
//! coordinate and its ancestors are touched, so the work is O(n d²) for tree
//! depth `d` and the unrolled symbolic form stays small.

use symdyn_model::Model;

use crate::scalar::Scalar;
use crate::workspace::Arena;

/// The parent of each velocity coordinate in the tree of coordinates
/// (Featherstone's `λ`, expanded to multi-DoF joints) into `parent`: the
/// joint's previous coordinate, else the last coordinate of the nearest
/// ancestor joint that has one.
///
/// Mimic joints couple coordinates across branches, so `M` loses the tree's
/// sparsity: then every coordinate's parent is the previous one, and the
/// factorisation is the dense one.
pub fn dof_parents(model: &Model, parent: &mut [Option<usize>]) {
    if model.mimic_joints().next().is_some() {
        for (k, p) in parent.iter_mut().enumerate().take(model.nv()) {
            *p = k.checked_sub(1);
        }
        return;
    }
    for joint in &model.joints {
        let mut above = joint.parent;
        let mut inherited = None;
        while let Some(p) = above {
            if let Some(last) = model.joints[p].v_range().last() {
                inherited = Some(last);
                break;
            }
            above = model.joints[p].parent;
        }
        for (k, idx) in joint.v_range().enumerate() {
            parent[idx] = if k == 0 { inherited } else { Some(idx - 1) };
        }
    }
}

/// Solves `M x = rhs` in place: `h` holds `M` (row-major `n × n`, `n` =
/// `parent.len()`) and is overwritten by the factors (`D` on the diagonal,
/// `L` below it), `x` holds `rhs` and becomes the solution.
///
/// `pivot_vanishes(k, D_k)` is asked of each pivot before it is inverted;
/// `Err(k)` for the first that does (a symbolic scalar answers for a
/// structural zero, a numeric one against a tolerance).
pub fn solve_mass_matrix<S: Scalar, A: Arena>(
    parent: &[Option<usize>],
    h: &mut [S],
    x: &mut [S],
    mut pivot_vanishes: impl FnMut(usize, S) -> bool,
) -> Result<(), usize> {
    let n = parent.len();
    let at = |r: usize, c: usize| r * n + c;
    let one = S::one();
    let mut inv_d = A::buf(n, one);
    let inv_d = inv_d.as_mut();
    // Factorise: H_kk becomes D_k, H_ki (i an ancestor of k) becomes L_ki.
    for k in (0..n).rev() {
        if pivot_vanishes(k, h[at(k, k)]) {
            return Err(k);
        }
        inv_d[k] = one / h[at(k, k)];
        let mut i = parent[k];
        while let Some(ii) = i {
            let a = h[at(k, ii)] * inv_d[k];
            let mut j = Some(ii);
            while let Some(jj) = j {
                let t = a * h[at(k, jj)];
                let e = h[at(ii, jj)] - t;
                h[at(ii, jj)] = e;
                h[at(jj, ii)] = e;
                j = parent[jj];
            }
            h[at(k, ii)] = a;
            i = parent[ii];
        }
    }
    // Solve Lᵀ y = rhs, then D, then L x = y.
    for i in (0..n).rev() {
        let mut j = parent[i];
        while let Some(jj) = j {
            let t = h[at(i, jj)] * x[i];
            x[jj] = x[jj] - t;
            j = parent[jj];
        }
    }
    for i in 0..n {
        x[i] = x[i] * inv_d[i];
    }
    for i in 0..n {
        let mut j = parent[i];
        while let Some(jj) = j {
            let t = h[at(i, jj)] * x[jj];
            x[i] = x[i] - t;
            j = parent[jj];
        }
    }
    Ok(())
}
