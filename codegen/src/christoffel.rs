//! Christoffel symbols of the first kind from symbolic derivatives of `M`,
//! and the Coriolis matrix built from them.

use std::collections::HashMap;

use crate::expr::{Id, Input};
use crate::kinematics::SymModel;
use crate::signature::Arg;

/// `Γ[i][j][k] = ½(∂m_ij/∂q_k + ∂m_ik/∂q_j − ∂m_jk/∂q_i)`, flattened
/// `i·n² + j·n + k`. Uses `Γ_ijk = Γ_ikj` (one node for both) and derivatives
/// that fold to zero.
pub fn christoffel(sm: &mut SymModel, m: &[Vec<Id>]) -> Vec<Id> {
    let n = sm.model.nv();
    let g = &mut sm.g;
    // dm[k][i][j] = ∂m_ij/∂q_k, upper triangle differentiated once.
    let mut upper = Vec::with_capacity(n * (n + 1) / 2);
    for i in 0..n {
        for j in i..n {
            upper.push(m[i][j]);
        }
    }
    let zero = g.zero();
    let mut dm = vec![vec![vec![zero; n]; n]; n];
    for (k, dk) in dm.iter_mut().enumerate() {
        let d = g.diff(
            &upper,
            Input {
                arg: Arg::Q.id(),
                index: k as u16,
            },
        );
        let mut it = d.into_iter();
        for i in 0..n {
            for j in i..n {
                let v = it.next().expect("one derivative per entry");
                dk[i][j] = v;
                dk[j][i] = v;
            }
        }
    }
    let half = g.constant(0.5);
    let mut gamma = vec![zero; n * n * n];
    for i in 0..n {
        for j in 0..n {
            for k in j..n {
                let a = g.add(dm[k][i][j], dm[j][i][k]);
                let b = g.sub(a, dm[i][j][k]);
                let e = g.mul(half, b);
                gamma[i * n * n + j * n + k] = e;
                gamma[i * n * n + k * n + j] = e;
            }
        }
    }
    gamma
}

/// `C[i][j] = Σ_k Γ[i][j][k] q̇_k`, flattened row-major.
pub fn coriolis_matrix(sm: &mut SymModel, gamma: &[Id]) -> Vec<Id> {
    let n = sm.model.nv();
    let qd = sm.qd.clone();
    let g = &mut sm.g;
    let mut c = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let terms: Vec<Id> = (0..n)
                .map(|k| g.mul(gamma[i * n * n + j * n + k], qd[k]))
                .collect();
            c.push(g.sum(terms));
        }
    }
    c
}

/// The same Coriolis matrix without forming Γ, in O(n²) expressions:
/// `C = ½ (Ṁ + ∂p/∂q − (∂p/∂q)ᵀ)` with `p = M q̇` the generalised momentum,
/// because `Σ_k ∂m_ij/∂q_k q̇_k = Ṁ_ij` and `Σ_k ∂m_ik/∂q_j q̇_k = ∂p_i/∂q_j`.
/// `Ṁ` is one forward-mode pass over `M`; `p` comes from body momenta in O(n).
pub fn coriolis_matrix_from_momentum(sm: &mut SymModel, m: &[Vec<Id>]) -> Vec<Id> {
    let n = sm.model.nv();
    let qd = sm.qd.clone();
    let p = crate::rnea::generalized_momentum(sm, &qd);
    let g = &mut sm.g;
    let tangent: HashMap<Input, Id> = (0..n)
        .map(|k| {
            (
                Input {
                    arg: Arg::Q.id(),
                    index: k as u16,
                },
                qd[k],
            )
        })
        .collect();
    let flat: Vec<Id> = m.iter().flatten().copied().collect();
    let mdot = g.diff_along(&flat, &tangent);
    // dp[j][i] = ∂p_i/∂q_j
    let dp: Vec<Vec<Id>> = (0..n)
        .map(|j| {
            g.diff(
                &p,
                Input {
                    arg: Arg::Q.id(),
                    index: j as u16,
                },
            )
        })
        .collect();
    let half = g.constant(0.5);
    let mut c = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let a = g.add(mdot[i * n + j], dp[j][i]);
            let b = g.sub(a, dp[i][j]);
            c.push(g.mul(half, b));
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use symdyn_model::Model;

    /// On a tree, `m_ij` and `C_ij` of joints on different branches (neither
    /// supports the other) are structurally zero: the zero node, never a sum
    /// that happens to vanish, so the emitted code stores the constant 0 and
    /// computes nothing for them. Every other entry of M is a live
    /// expression (of C not always: a leaf's own `C_ii` folds to zero too).
    /// The bundled humanoid: legs, head and arms branch at the pelvis and at
    /// the torso.
    #[test]
    fn entries_between_branches_are_the_zero_node() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../generated/robots/humanoid.urdf"
        );
        let model = Model::from_urdf_file(path).unwrap();
        let mut sm = SymModel::new(&model);
        let m = crate::crba::mass_matrix(&mut sm);
        let gamma = christoffel(&mut sm, &m);
        let c_gamma = coriolis_matrix(&mut sm, &gamma);
        let c_momentum = coriolis_matrix_from_momentum(&mut sm, &m);
        let n = model.nv();
        let mut zeros = 0;
        for i in 0..n {
            for j in 0..n {
                let related = model.supports(i, j) || model.supports(j, i);
                let at = format!(
                    "[{i}][{j}] ({} / {})",
                    model.joints[i].name, model.joints[j].name
                );
                assert_eq!(sm.g.is_zero(m[i][j]), !related, "M{at}");
                if !related {
                    assert!(sm.g.is_zero(c_gamma[i * n + j]), "C (Γ form){at}");
                    assert!(sm.g.is_zero(c_momentum[i * n + j]), "C (momentum form){at}");
                    zeros += 1;
                }
            }
        }
        // 31 joints, 961 entries: 124 ancestor pairs (both orders) and the
        // diagonal are related, the other 682 are zero.
        assert_eq!(zeros, 682);
    }
}
