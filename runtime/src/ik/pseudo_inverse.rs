//! Pseudo-inverses of a `6 × N` Jacobian: Moore-Penrose by a one-sided Jacobi
//! SVD and damped least squares by a 6×6 Cholesky solve.
//!
//! nalgebra's `SVD` on a generic `SMatrix<f64, 6, N>` needs type-level bounds
//! (`Const<6>: DimMin<Const<N>>` and allocator bounds on the minimum
//! dimension) that every caller generic over `N` would have to repeat, so the
//! SVD here is a small one-sided (Hestenes) Jacobi SVD on fixed-size arrays:
//! exact to rounding, high relative accuracy in the small singular values, and
//! no heap allocation.

use nalgebra::{SMatrix, SVector, Vector6};

#[cfg(not(feature = "std"))]
use crate::math::Float;
use crate::robot::{Jacobian, JointVector, Real};

/// How `J⁺` in `Δq = κ J⁺ e` is formed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PseudoInverse {
    /// Moore-Penrose `J⁺ = V Σ⁺ Uᵀ` from the SVD; singular values at or below
    /// `rcond · σ_max` are treated as zero.
    MoorePenrose {
        /// Relative cut-off for singular values (e.g. `1e-10`).
        rcond: f64,
    },
    /// Damped least squares `J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹` (Nakamura/Wampler): the
    /// `lambda` given is `λ`, in the error's units (metres/radians), and
    /// the step minimises `‖J Δq − e‖² + λ² ‖Δq‖²`.
    DampedLeastSquares {
        /// Damping `λ > 0`.
        lambda: f64,
    },
}

impl Default for PseudoInverse {
    fn default() -> Self {
        PseudoInverse::MoorePenrose { rcond: 1e-10 }
    }
}

impl PseudoInverse {
    /// `J⁺ e` without forming `J⁺`.
    ///
    /// ```
    /// use nalgebra::{SMatrix, Vector6};
    /// use symdyn_runtime::ik::PseudoInverse;
    /// // Rank 1: only the first row of J is non-zero.
    /// let mut j = SMatrix::<f64, 6, 2>::zeros();
    /// j[(0, 0)] = 2.0;
    /// let e = Vector6::new(4.0, 1.0, 0.0, 0.0, 0.0, 0.0);
    /// let dq = PseudoInverse::MoorePenrose { rcond: 1e-12 }.apply(&j, &e);
    /// assert!((dq[0] - 2.0).abs() < 1e-15 && dq[1] == 0.0);
    /// ```
    pub fn apply<const N: usize>(&self, j: &Jacobian<N>, e: &Vector6<f64>) -> JointVector<N> {
        match *self {
            PseudoInverse::MoorePenrose { rcond } => Svd::new(j).solve(e, rcond),
            PseudoInverse::DampedLeastSquares { lambda } => {
                damped_solve(j, e, lambda * lambda).unwrap_or_else(|| Svd::new(j).solve(e, 1e-10))
            }
        }
    }

    /// The `N × 6` matrix `J⁺` itself (for inspection and tests).
    ///
    /// ```
    /// use nalgebra::SMatrix;
    /// use symdyn_runtime::ik::PseudoInverse;
    /// let j = SMatrix::<f64, 6, 7>::from_fn(|r, c| ((r * 7 + c) as f64).sin());
    /// let p = PseudoInverse::MoorePenrose { rcond: 1e-12 }.matrix(&j);
    /// assert!((j * p * j - j).norm() < 1e-12); // a Penrose condition
    /// ```
    pub fn matrix<const N: usize>(&self, j: &Jacobian<N>) -> SMatrix<f64, N, 6> {
        let mut p = SMatrix::<f64, N, 6>::zeros();
        for c in 0..6 {
            let col = self.apply(j, &Vector6::from_fn(|r, _| if r == c { 1.0 } else { 0.0 }));
            p.set_column(c, &col);
        }
        p
    }
}

/// The damped step `Δq = Jᵀ (J Jᵀ + μ I₆)⁻¹ e = (JᵀJ + μ Iₙ)⁻¹ Jᵀ e` by a
/// Cholesky factorisation of the smaller of the two systems: the 6×6 one for
/// `N ≥ 6` (redundant arms), the `N×N` one for `N < 6`. (For `N < 6`, `J Jᵀ`
/// has a null space, the 6×6 system's condition is `~σ²/μ`, and the push-through
/// form would lose digits as `μ → 0`.) `None` if the system is not numerically
/// positive definite (a pivot ≤ 0 or NaN). Generic over the scalar: the
/// Levenberg-Marquardt step runs in `f32` too.
pub(crate) fn damped_solve<const N: usize, T: Real>(
    j: &Jacobian<N, T>,
    e: &Vector6<T>,
    mu: T,
) -> Option<JointVector<N, T>> {
    if N >= 6 {
        // Lower triangle of A = J Jᵀ + μ I.
        let mut a = SMatrix::<T, 6, 6>::zeros();
        for r in 0..6 {
            for c in 0..=r {
                let mut s = T::zero();
                for k in 0..N {
                    s += j[(r, k)] * j[(c, k)];
                }
                a[(r, c)] = s;
            }
            a[(r, r)] += mu;
        }
        let y = cholesky_solve(a, *e)?;
        Some(j.transpose() * y)
    } else {
        // Lower triangle of A = JᵀJ + μ I.
        let mut a = SMatrix::<T, N, N>::zeros();
        for r in 0..N {
            for c in 0..=r {
                a[(r, c)] = j.column(r).dot(&j.column(c));
            }
            a[(r, r)] += mu;
        }
        cholesky_solve(a, j.transpose() * e)
    }
}

/// Solves `A x = b` for symmetric positive definite `A`, of which only the
/// lower triangle is read, by an in-place Cholesky factorisation `A = L Lᵀ`.
fn cholesky_solve<const M: usize, T: Real>(
    mut a: SMatrix<T, M, M>,
    mut b: SVector<T, M>,
) -> Option<SVector<T, M>> {
    for k in 0..M {
        let mut d = a[(k, k)];
        for p in 0..k {
            d -= a[(k, p)] * a[(k, p)];
        }
        // A pivot ≤ 0 or NaN.
        if d.partial_cmp(&T::zero()) != Some(core::cmp::Ordering::Greater) {
            return None;
        }
        let d = d.sqrt();
        a[(k, k)] = d;
        let inv = T::one() / d;
        for r in (k + 1)..M {
            let mut s = a[(r, k)];
            for p in 0..k {
                s -= a[(r, p)] * a[(k, p)];
            }
            a[(r, k)] = s * inv;
        }
    }
    // L y = b, then Lᵀ x = y, in place.
    for r in 0..M {
        let mut s = b[r];
        for p in 0..r {
            s -= a[(r, p)] * b[p];
        }
        b[r] = s / a[(r, r)];
    }
    for r in (0..M).rev() {
        let mut s = b[r];
        for p in (r + 1)..M {
            s -= a[(p, r)] * b[p];
        }
        b[r] = s / a[(r, r)];
    }
    Some(b)
}

/// One-sided Jacobi SVD of a `6 × N` matrix: `A V = W` with `W`'s columns
/// mutually orthogonal, `σ_i = ‖w_i‖`, so `A = Σ (w_i/σ_i) σ_i v_iᵀ`.
struct Svd<const N: usize> {
    w: SMatrix<f64, 6, N>,
    v: SMatrix<f64, N, N>,
}

impl<const N: usize> Svd<N> {
    fn new(a: &Jacobian<N>) -> Self {
        let mut w = *a;
        let mut v = SMatrix::<f64, N, N>::identity();
        // A column already below ε‖A‖ is a zero singular value: rotating it
        // against others changes nothing that `solve` keeps. Without this
        // test a wide (6 × 7) Jacobian never meets the relative orthogonality
        // test — its extra column shrinks towards 1e-156 — and every call ran
        // all 64 sweeps.
        let negligible = f64::EPSILON * f64::EPSILON * a.norm_squared();
        for _sweep in 0..64 {
            let mut rotated = false;
            for p in 0..N {
                for q in (p + 1)..N {
                    let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                    for r in 0..6 {
                        let (x, y) = (w[(r, p)], w[(r, q)]);
                        alpha += x * x;
                        beta += y * y;
                        gamma += x * y;
                    }
                    if gamma == 0.0
                        || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt()
                        || alpha.min(beta) <= negligible
                    {
                        continue;
                    }
                    rotated = true;
                    let zeta = (beta - alpha) / (2.0 * gamma);
                    let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                    let c = 1.0 / (1.0 + t * t).sqrt();
                    let s = c * t;
                    for r in 0..6 {
                        let (x, y) = (w[(r, p)], w[(r, q)]);
                        w[(r, p)] = c * x - s * y;
                        w[(r, q)] = s * x + c * y;
                    }
                    for r in 0..N {
                        let (x, y) = (v[(r, p)], v[(r, q)]);
                        v[(r, p)] = c * x - s * y;
                        v[(r, q)] = s * x + c * y;
                    }
                }
            }
            if !rotated {
                break;
            }
        }
        Self { w, v }
    }

    /// `A⁺ e = Σ_{σ_i > rcond σ_max} v_i (w_i · e) / σ_i²`.
    fn solve(&self, e: &Vector6<f64>, rcond: f64) -> JointVector<N> {
        let sq: SVector<f64, N> = SVector::from_fn(|i, _| self.w.column(i).norm_squared());
        let smax2 = sq.max();
        let cut2 = rcond * rcond * smax2;
        let mut x = JointVector::<N>::zeros();
        if smax2 == 0.0 {
            return x;
        }
        for i in 0..N {
            if sq[i] > cut2 && sq[i] > 0.0 {
                let coef = self.w.column(i).dot(e) / sq[i];
                x += self.v.column(i) * coef;
            }
        }
        x
    }
}
