//! The IK benchmark protocol, shared by `benches/ik.rs`:
//! problems (random reachable targets and random seeds, fixed RNG seed),
//! independent verification of a claimed solution, the bridge to `k`'s
//! nalgebra 0.30 types, and order statistics.
//!
//! - A problem is a target pose `T = FK(q_target)` (generated FK) with
//!   `q_target` uniform within the URDF joint limits, and a seed drawn the same
//!   way, independently. The same problems go to every solver.
//! - A result counts as a success only if the solver says it converged **and**
//!   an FK from another library puts the returned `q` within 1e-6 m and
//!   1e-6 rad (geodesic angle) of the target, with `q` inside the URDF limits.
//!   symdyn's answers are checked with `k`'s FK, `k`'s answers with symdyn's
//!   generated FK (the two agree to 1e-9, `support/peers.rs`).

#![allow(dead_code)]

use k::nalgebra as kna;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn::runtime::{JointVector, Kinematics, RigidTransform};

/// Position tolerance, metres.
pub const TOL_POSITION: f64 = 1e-6;
/// Orientation tolerance (geodesic angle), radians.
pub const TOL_ORIENTATION: f64 = 1e-6;
/// The fixed RNG seed of the problems.
pub const RNG_SEED: u64 = 0x1c_5eed;

/// One IK problem.
pub struct Problem<const N: usize> {
    /// The configuration the target was made from (one exact answer).
    pub q_target: JointVector<N>,
    /// Base → tip target pose.
    pub target: RigidTransform,
    /// The same pose for `k`.
    pub k_target: kna::Isometry3<f64>,
    /// Row-major homogeneous target, for the verifier.
    pub target_h: [[f64; 4]; 4],
    /// The start configuration.
    pub seed: JointVector<N>,
    /// The same, as `k` takes it.
    pub seed_vec: Vec<f64>,
}

/// `n` problems for `robot` (targets by its FK), from `RNG_SEED` mixed with `salt`.
pub fn problems<const N: usize, R: Kinematics<N>>(
    robot: &R,
    n: usize,
    salt: u64,
) -> Vec<Problem<N>> {
    let (lo, hi) = (robot.q_min(), robot.q_max());
    assert!(
        (0..N).all(|i| lo[i].is_finite() && hi[i].is_finite() && lo[i] < hi[i]),
        "the protocol needs finite joint limits"
    );
    let mut rng = ChaCha8Rng::seed_from_u64(RNG_SEED ^ salt);
    (0..n)
        .map(|_| {
            let q_target = JointVector::<N>::from_fn(|i, _| rng.random_range(lo[i]..=hi[i]));
            let seed = JointVector::<N>::from_fn(|i, _| rng.random_range(lo[i]..=hi[i]));
            let target = robot.fk(&q_target);
            Problem {
                q_target,
                k_target: to_k_isometry(&target),
                target_h: target.to_homogeneous(),
                target,
                seed,
                seed_vec: seed.iter().copied().collect(),
            }
        })
        .collect()
}

/// A symdyn pose as `k`'s (nalgebra 0.30) `Isometry3`.
pub fn to_k_isometry(t: &RigidTransform) -> kna::Isometry3<f64> {
    let r = kna::Matrix3::from_fn(|i, j| t.rotation[(i, j)]);
    let rot = kna::UnitQuaternion::from_rotation_matrix(&kna::Rotation3::from_matrix_unchecked(r));
    let p = &t.translation;
    kna::Isometry3::from_parts(kna::Translation3::new(p[0], p[1], p[2]), rot)
}

/// Row-major homogeneous matrix of a `k` pose.
pub fn k_rows(t: &kna::Isometry3<f64>) -> [[f64; 4]; 4] {
    let m = t.to_homogeneous();
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
}

/// Position distance (m) and geodesic angle (rad) between two row-major
/// homogeneous poses; the angle by `atan2(sin, cos)` of `R_aᵀ R_b`, accurate
/// near 0 (unlike `acos` of the trace).
pub fn pose_distance(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> (f64, f64) {
    let dp = (0..3)
        .map(|i| (a[i][3] - b[i][3]).powi(2))
        .sum::<f64>()
        .sqrt();
    // R = R_aᵀ R_b.
    let r = |i: usize, j: usize| (0..3).map(|k| a[k][i] * b[k][j]).sum::<f64>();
    let vee = [r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)];
    let s = 0.5 * vee.iter().map(|x| x * x).sum::<f64>().sqrt();
    let c = 0.5 * (r(0, 0) + r(1, 1) + r(2, 2) - 1.0);
    (dp, s.atan2(c))
}

/// The verdict on one claimed solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// Within both tolerances and the limits.
    pub ok: bool,
    /// Position error by the verifier's FK, m.
    pub position: f64,
    /// Orientation error by the verifier's FK, rad.
    pub orientation: f64,
    /// Inside `[lower, upper]` for every joint.
    pub in_limits: bool,
}

/// Checks `q` against `target` with the verifier's FK `fk` and the limits.
pub fn verify(
    fk_of_q: &[[f64; 4]; 4],
    target: &[[f64; 4]; 4],
    q: &[f64],
    lower: &[f64],
    upper: &[f64],
) -> Verdict {
    let (position, orientation) = pose_distance(fk_of_q, target);
    let in_limits = q
        .iter()
        .zip(lower.iter().zip(upper))
        .all(|(x, (lo, hi))| x.is_finite() && lo <= x && x <= hi);
    Verdict {
        ok: position <= TOL_POSITION && orientation <= TOL_ORIENTATION && in_limits,
        position,
        orientation,
        in_limits,
    }
}

/// Quantile `p ∈ [0, 1]` of sorted data (nearest rank: the smallest value with
/// at least `p · n` values at or below it).
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    assert!(!sorted.is_empty());
    let rank = ((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

/// Median of sorted data (mean of the middle two for even length).
pub fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// Absolute path of a bundled URDF.
pub fn urdf_path(robot: &str) -> String {
    format!(
        "{}/../generated/robots/{robot}.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}
