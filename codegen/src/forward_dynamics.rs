//! Symbolic forward dynamics: `q̈ = M⁻¹ (τ − b)` with the unrolled sparse
//! `Lᵀ D L` factorisation of `M` of `symdyn_algorithms::forward_dynamics`,
//! and the generation-time check that `M` is positive definite.

use nalgebra::{DMatrix, SymmetricEigen};
use symdyn_model::Model;

use symdyn_algorithms::{Heap, Scalar, forward_dynamics as generic};

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::scalar::{Sym, syms};

/// The parent of each velocity coordinate in the tree of coordinates
/// ([`symdyn_algorithms::forward_dynamics::dof_parents`]).
pub fn dof_parents(model: &Model) -> Vec<Option<usize>> {
    let mut parent = vec![None; model.nv()];
    generic::dof_parents(model, &mut parent);
    parent
}

/// Solves `M x = rhs` symbolically (`m` from [`crate::crba::mass_matrix`]):
/// [`symdyn_algorithms::forward_dynamics::solve_mass_matrix`] on graph handles.
///
/// `Err(k)` when the pivot of coordinate `k` is the constant zero: `M` is
/// singular for every `q` (a joint that moves no mass and no inertia).
pub fn solve_mass_matrix(sm: &mut SymModel, m: &[Vec<Id>], rhs: &[Id]) -> Result<Vec<Id>, usize> {
    let parent = dof_parents(sm.model);
    let mut h: Vec<Sym> = m.iter().flatten().map(|&x| Sym(x)).collect();
    let mut x = syms(rhs);
    sm.g.scope(|| {
        generic::solve_mass_matrix::<Sym, Heap>(&parent, &mut h, &mut x, |_, d| {
            d.is_structural_zero()
        })
    })?;
    Ok(x.into_iter().map(|s| s.0).collect())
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
    // Per independent joint: its coordinate range, or None for a joint of
    // several coordinates (free-flyer, ball, planar), which sits at its
    // neutral configuration (M does not depend on a free-flyer's pose).
    let joints: Vec<_> = sm.model.independent_joints().collect();
    let ranges: Vec<Option<(f64, f64)>> = joints
        .iter()
        .map(|j| {
            if j.kind.nq() != 1 {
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
                    return joints[k].kind.neutral().to_vec();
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
