//! Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` by CRBA, RNE and a Cholesky solve.
//!
//! `M(q)` is positive definite only when every joint moves some inertia.
//! A massless leaf body (a URDF link without `<inertial>`, common for tool
//! frames), or a point mass on the axis of the revolute joint that carries it,
//! gives a joint with no inertia: `M` is singular and `q̈` undetermined.
//! [`try_forward_dynamics`] reports that as an error; [`forward_dynamics`]
//! answers with a documented, finite choice (the degenerate joints are locked).

use core::fmt;

use nalgebra::{Cholesky, Vector3};

use crate::crba::crba;
use crate::rnea::nonlinear_effects;
use crate::robot::{JointMatrix, JointVector};
use symdyn_model::Model;

/// Why forward dynamics has no unique answer.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ForwardDynamicsError {
    /// The mass matrix is not positive definite (to working precision): the
    /// Cholesky pivot of `joint` (the first such joint in model order) is
    /// `pivot`, at or below `tolerance`, i.e. `joint` moves no inertia that
    /// the joints before it do not already account for.
    SingularMassMatrix {
        /// Index of the first joint whose pivot vanished.
        joint: usize,
        /// That pivot, `M_jj − Σ_{k<j} L_jk²` (NaN if the input was not finite).
        pivot: f64,
        /// The threshold, `N ε max_k M_kk`.
        tolerance: f64,
    },
}

impl fmt::Display for ForwardDynamicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::SingularMassMatrix {
                joint,
                pivot,
                tolerance,
            } => write!(
                f,
                "mass matrix is singular: joint {joint} has Cholesky pivot {pivot:e} \
                 (tolerance {tolerance:e}); does it move any mass?"
            ),
        }
    }
}

impl std::error::Error for ForwardDynamicsError {}

/// Pivots at or below `N ε max_k M_kk` count as zero: the LAPACK `pstrf`
/// default, below which the factor carries no significant digit.
fn pivot_tolerance<const N: usize>(m: &JointMatrix<N>) -> f64 {
    let max_diag = (0..N).fold(0.0f64, |a, k| a.max(m[(k, k)]));
    N as f64 * f64::EPSILON * max_diag
}

/// A pivot at or below the tolerance, or NaN (from non-finite input), which
/// must not be divided by either.
fn vanishes(pivot: f64, tol: f64) -> bool {
    pivot <= tol || pivot.is_nan()
}

/// Forward dynamics, failing when `M(q)` is not positive definite.
///
/// Solves `M(q) q̈ = τ − RNE(q, q̇, 0)` with a stack-allocated Cholesky
/// factorisation. Returns [`ForwardDynamicsError::SingularMassMatrix`] when
/// a pivot is at or below `N ε max_k M_kk` (including a non-positive one, and
/// NaN from non-finite inputs), instead of an answer with no correct digit.
///
/// # Panics
/// If `model.dof() != N`.
pub fn try_forward_dynamics<const N: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &JointVector<N>,
    qd: &JointVector<N>,
    tau: &JointVector<N>,
) -> Result<JointVector<N>, ForwardDynamicsError> {
    let m = crba(model, q);
    let rhs = tau - nonlinear_effects(model, gravity, q, qd);
    solve_definite(&m, &rhs)
}

/// Forward dynamics that always returns a finite answer for finite inputs.
///
/// When `M(q)` is positive definite this is [`try_forward_dynamics`]. When it
/// is not, the joints whose Cholesky pivot vanishes (see
/// [`ForwardDynamicsError`]) are treated as **locked**: their accelerations are
/// set to zero and the equations of the other joints are solved exactly,
/// `M_AA q̈_A = (τ − C q̇ − g)_A` over the set `A` of the remaining joints.
/// For a massless leaf this is the natural answer: nothing it could do
/// affects the rest of the robot, which moves exactly as it would without it.
///
/// # Panics
/// If `model.dof() != N`.
pub fn forward_dynamics<const N: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &JointVector<N>,
    qd: &JointVector<N>,
    tau: &JointVector<N>,
) -> JointVector<N> {
    let m = crba(model, q);
    let rhs = tau - nonlinear_effects(model, gravity, q, qd);
    solve_locking(&m, &rhs)
}

/// `M⁻¹ b`, with the joints of vanishing pivots locked as in [`forward_dynamics`].
pub(crate) fn solve_locking<const N: usize>(
    m: &JointMatrix<N>,
    b: &JointVector<N>,
) -> JointVector<N> {
    solve_definite(m, b).unwrap_or_else(|_| solve_semidefinite(m, b, pivot_tolerance(m)))
}

/// `M⁻¹ b` by nalgebra's (stack-allocated) Cholesky, or the first vanishing pivot.
pub(crate) fn solve_definite<const N: usize>(
    m: &JointMatrix<N>,
    b: &JointVector<N>,
) -> Result<JointVector<N>, ForwardDynamicsError> {
    let tolerance = pivot_tolerance(m);
    let singular = |(joint, pivot)| ForwardDynamicsError::SingularMassMatrix {
        joint,
        pivot,
        tolerance,
    };
    match Cholesky::new(*m) {
        Some(chol) => {
            // nalgebra's Cholesky only rejects pivots ≤ 0; a tiny positive
            // pivot is just as singular at working precision.
            let l = chol.l_dirty();
            match (0..N)
                .map(|k| (k, l[(k, k)] * l[(k, k)]))
                .find(|&(_, d)| vanishes(d, tolerance))
            {
                Some(small) => Err(singular(small)),
                None => Ok(chol.solve(b)),
            }
        }
        // nalgebra stops at the first pivot ≤ 0 (or NaN) without saying
        // which; the semi-definite factorisation finds it (or an earlier
        // tiny positive one, just as singular). Should rounding put that
        // factorisation's pivots all above the tolerance, it is a plain
        // Cholesky factorisation of a definite matrix: solve with it.
        None => match first_small_pivot(m, tolerance) {
            Some(small) => Err(singular(small)),
            None => Ok(solve_semidefinite(m, b, tolerance)),
        },
    }
}

/// The first pivot of the Cholesky factorisation of `m` at or below `tol`,
/// with its joint; `None` if `m` is positive definite to that tolerance.
fn first_small_pivot<const N: usize>(m: &JointMatrix<N>, tol: f64) -> Option<(usize, f64)> {
    let (_, dropped) = semidefinite_cholesky(m, tol);
    dropped
        .iter()
        .position(|d| d.is_some())
        .map(|k| (k, dropped[k].unwrap_or(f64::NAN)))
}

/// Cholesky factorisation `M = L Lᵀ` of a positive semi-definite matrix that
/// drops pivots at or below `tol`: a dropped joint's column of `L` is left
/// zero. Returns `L` and, per joint, `Some(pivot)` if it was dropped.
///
/// For a semi-definite `M`, a vanishing pivot means the rest of that row of
/// the Schur complement vanishes too, so the kept rows and columns satisfy
/// `M_AA = L_AA L_AAᵀ` exactly, whatever was dropped.
fn semidefinite_cholesky<const N: usize>(
    m: &JointMatrix<N>,
    tol: f64,
) -> (JointMatrix<N>, [Option<f64>; N]) {
    let mut l = JointMatrix::<N>::zeros();
    let mut dropped = [None; N];
    for j in 0..N {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if vanishes(d, tol) {
            dropped[j] = Some(d);
            continue;
        }
        let ljj = d.sqrt();
        l[(j, j)] = ljj;
        for i in j + 1..N {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / ljj;
        }
    }
    (l, dropped)
}

/// Solves `M x = b` over the joints whose pivots survive, with `x = 0` on the
/// dropped ones (see [`forward_dynamics`]).
fn solve_semidefinite<const N: usize>(
    m: &JointMatrix<N>,
    b: &JointVector<N>,
    tol: f64,
) -> JointVector<N> {
    let (l, dropped) = semidefinite_cholesky(m, tol);
    // L y = b over the kept rows; dropped columns of L are zero, so y on the
    // dropped joints never enters, and is left at zero.
    let mut y = JointVector::<N>::zeros();
    for i in 0..N {
        if dropped[i].is_some() {
            continue;
        }
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * y[k];
        }
        y[i] = s / l[(i, i)];
    }
    // Lᵀ x = y over the kept rows, x = 0 on the dropped joints.
    let mut x = JointVector::<N>::zeros();
    for i in (0..N).rev() {
        if dropped[i].is_some() {
            continue;
        }
        let mut s = y[i];
        for k in i + 1..N {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn semidefinite_solve_locks_the_null_joint() {
        // Joint 1 carries nothing: row and column 1 are zero.
        let m = JointMatrix::<3>::new(4.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 3.0);
        let b = JointVector::<3>::new(1.0, 5.0, 2.0);
        let x = solve_semidefinite(&m, &b, pivot_tolerance(&m));
        assert_eq!(x[1], 0.0);
        // The kept equations hold: 4 x0 + x2 = 1, x0 + 3 x2 = 2.
        assert!((4.0 * x[0] + x[2] - 1.0).abs() < 1e-15);
        assert!((x[0] + 3.0 * x[2] - 2.0).abs() < 1e-15);
        assert_eq!(first_small_pivot(&m, pivot_tolerance(&m)), Some((1, 0.0)));
    }

    #[test]
    fn semidefinite_solve_of_a_definite_matrix_is_exact() {
        let m = JointMatrix::<3>::new(4.0, 2.0, 1.0, 2.0, 5.0, 0.5, 1.0, 0.5, 3.0);
        let b = JointVector::<3>::new(1.0, -2.0, 0.5);
        let x = solve_semidefinite(&m, &b, pivot_tolerance(&m));
        assert!((m * x - b).norm() < 1e-14);
    }
}
