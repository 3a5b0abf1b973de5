//! Symbolic forward dynamics: `q̈ = M⁻¹ (τ − b)` with an unrolled sparse
//! `Lᵀ D L` factorisation of `M` (Featherstone, RBDA §6.5). Ordering the
//! factorisation from the leaves causes no fill-in on a tree: only entries
//! between a body and its ancestors are touched.

use nalgebra::{DMatrix, SymmetricEigen};
use symdyn_model::Model;

use crate::expr::Id;
use crate::kinematics::SymModel;

/// The parent of each velocity coordinate in the tree of coordinates
/// (Featherstone's `λ`, expanded to multi-DoF joints): the joint's previous
/// coordinate, else the last coordinate of the nearest ancestor joint that has one.
///
/// Mimic joints couple coordinates across branches, so `M` loses the tree's
/// sparsity: then every coordinate's parent is the previous one, and the
/// factorisation is the dense one.
pub fn dof_parents(model: &Model) -> Vec<Option<usize>> {
    if model.mimic_joints().next().is_some() {
        return (0..model.nv()).map(|k| k.checked_sub(1)).collect();
    }
    let mut parent = vec![None; model.nv()];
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
    parent
}

/// Solves `M x = rhs` symbolically (`m` from [`crate::crba::mass_matrix`]).
///
/// `Err(k)` when the pivot of coordinate `k` is the constant zero: `M` is
/// singular for every `q` (a joint that moves no mass and no inertia).
pub fn solve_mass_matrix(sm: &mut SymModel, m: &[Vec<Id>], rhs: &[Id]) -> Result<Vec<Id>, usize> {
    let n = sm.model.nv();
    let parent = dof_parents(sm.model);
    let g = &mut sm.g;
    let mut h: Vec<Vec<Id>> = m.to_vec();
    let one = g.one();
    let mut inv_d = vec![one; n];
    // Factorise: H_kk becomes D_k, H_ki (i an ancestor of k) becomes L_ki.
    for k in (0..n).rev() {
        if g.value(h[k][k]) == Some(0.0) {
            return Err(k);
        }
        inv_d[k] = g.div(one, h[k][k]);
        let mut i = parent[k];
        while let Some(ii) = i {
            let a = g.mul(h[k][ii], inv_d[k]);
            let mut j = Some(ii);
            while let Some(jj) = j {
                let t = g.mul(a, h[k][jj]);
                let e = g.sub(h[ii][jj], t);
                h[ii][jj] = e;
                h[jj][ii] = e;
                j = parent[jj];
            }
            h[k][ii] = a;
            i = parent[ii];
        }
    }
    // Solve Lᵀ y = rhs, then D, then L x = y.
    let mut x = rhs.to_vec();
    for i in (0..n).rev() {
        let mut j = parent[i];
        while let Some(jj) = j {
            let t = g.mul(h[i][jj], x[i]);
            x[jj] = g.sub(x[jj], t);
            j = parent[jj];
        }
    }
    for i in 0..n {
        x[i] = g.mul(x[i], inv_d[i]);
    }
    for i in 0..n {
        let mut j = parent[i];
        while let Some(jj) = j {
            let t = g.mul(h[i][jj], x[jj]);
            x[i] = g.sub(x[i], t);
            j = parent[jj];
        }
    }
    Ok(x)
}

/// Why the mass matrix cannot be inverted at a sampled configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Indefinite {
    /// The configuration.
    pub q: Vec<f64>,
    /// The smallest and the largest eigenvalue of `M(q)` there.
    pub eigenvalues: (f64, f64),
    /// The coordinates that carry the eigenvector of the smallest eigenvalue.
    pub coordinates: Vec<usize>,
}

/// Evaluates `M` (constant inertial parameters) at `q = 0` and at a few fixed
/// configurations spread over the joint ranges, and reports the first at
/// which it is not positive definite: the safety net for inertias that load
/// with a warning. A structurally zero pivot is caught earlier, by
/// [`solve_mass_matrix`].
pub fn check_positive_definite(sm: &SymModel, m: &[Vec<Id>]) -> Result<(), Indefinite> {
    let n = sm.model.nv();
    let flat: Vec<Id> = m.iter().flatten().copied().collect();
    // Per independent joint: its coordinate range, or None for a free-flyer,
    // which sits at the neutral pose (M does not depend on the base pose).
    let ranges: Vec<Option<(f64, f64)>> = sm
        .model
        .independent_joints()
        .map(|j| {
            if j.kind == symdyn_model::JointKind::FreeFlyer {
                return None;
            }
            let bound = if j.kind.is_rotational() {
                core::f64::consts::PI
            } else {
                0.5
            };
            Some((j.lower.max(-bound), j.upper.min(bound)))
        })
        .collect();
    for sample in 0..4 {
        // Fixed, irregular points: sample 0 is q = 0 clamped into the limits.
        let q: Vec<f64> = ranges
            .iter()
            .enumerate()
            .flat_map(|(k, range)| {
                let Some((lo, hi)) = *range else {
                    return vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
                };
                let t = if sample == 0 {
                    0.5
                } else {
                    (0.5 + 0.5 * ((k as f64 + 1.0) * 1.618 * sample as f64).sin()).clamp(0.0, 1.0)
                };
                vec![if sample == 0 && lo <= 0.0 && hi >= 0.0 {
                    0.0
                } else {
                    lo + t * (hi - lo)
                }]
            })
            .collect();
        let values = sm.g.eval(&flat, |input| q[input.index as usize]);
        if !values.iter().all(|x| x.is_finite()) {
            // Overflowing constants: refused with their own message before emission.
            return Ok(());
        }
        let eig = SymmetricEigen::new(DMatrix::from_row_slice(n, n, &values));
        let (imin, &min) = eig
            .eigenvalues
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .expect("n > 0");
        let max = eig.eigenvalues.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
        // Values are finite here, so this also catches a NaN-free zero.
        if min <= 1e-12 * max {
            let v = eig.eigenvectors.column(imin);
            let vmax = v.amax();
            let coordinates = (0..n).filter(|&k| v[k].abs() >= 0.3 * vmax).collect();
            return Err(Indefinite {
                q,
                eigenvalues: (min, max),
                coordinates,
            });
        }
    }
    Ok(())
}
