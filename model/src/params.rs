//! The inertial parameters of a model, and its base parameters.
//!
//! Body `b` (moving bodies in model order, fixed joints merged) has the 10
//! parameters `params[10 b .. 10 b + 10]`,
//! `[m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`, with the rotational
//! inertia about the body frame's origin in body axes (Pinocchio's order;
//! [`SpatialInertia::from_params`]). Inverse dynamics is linear in them:
//! `τ = Y(q, q̇, q̈) π`.
//!
//! Not every parameter can be told from joint torques: some never move
//! (the first body's inertia about axes other than its joint's), others only
//! in fixed combinations. The *base parameters* are a set of independent
//! combinations `β = K π` with `Y π = Y_b β` for every state, `Y_b` the
//! regressor's columns of the base parameters. They are found numerically
//! ([`base_params_of`]) from the regressor stacked over fixed pseudo-random
//! states ([`sample_states`]). The generator (`symdyn-codegen`, symbolic
//! regressor) and the runtime (`symdyn-runtime`, generic regressor) share
//! both, so they find the same number of base parameters and the same
//! identifiable combinations. Which standard parameter's column stands for a
//! combination can differ between the two where columns tie to rounding
//! (the UR5e's `Ixx_1` and `Iyy_1` enter only as `Iyy_1 − Ixx_1`, so either
//! column serves).

use nalgebra::DMatrix;

use crate::Model;
use crate::spatial::SpatialInertia;

/// The model's (URDF) inertial parameters, 10 per body in model order.
pub fn model_params(model: &Model) -> Vec<f64> {
    model
        .joints
        .iter()
        .flat_map(|j| SpatialInertia::from(&j.inertia).to_params())
        .collect()
}

/// The name of parameter `k`, e.g. `m_2` or `Ixx_0` (body index after the underscore).
pub fn param_name(k: usize) -> String {
    const NAMES: [&str; 10] = [
        "m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz",
    ];
    format!("{}_{}", NAMES[k % 10], k / 10)
}

/// Relative threshold of the base-parameter rank: a pivot of the
/// column-pivoted QR of the stacked regressor counts when it is above this
/// fraction of the largest. Identifiable parameters of real robots stay
/// many orders above it; linear dependencies fall to rounding level (≈1e-15).
pub const BASE_PARAM_THRESHOLD: f64 = 1e-9;

/// One state `(q, q̇, q̈)` of [`sample_states`].
pub type State = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The fixed pseudo-random states at which the regressor is stacked to find
/// the base parameters: `max(8, ⌈4·10·bodies / nv⌉)` of them, positions
/// uniform within the joint limits clipped to `[−3, 3]`, velocities and
/// accelerations uniform in `[−1, 1]`. They depend on the model alone (a
/// small xorshift generator with a fixed seed), so generated constants do not
/// change between runs.
pub fn sample_states(model: &Model) -> Vec<State> {
    let (nv, p) = (model.nv(), 10 * model.bodies());
    let samples = (4 * p).div_ceil(nv.max(1)).max(8);
    let ranges: Vec<(f64, f64)> = model
        .independent_joints()
        .map(|j| (j.lower.max(-3.0), j.upper.min(3.0)))
        .collect();
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..samples)
        .map(|_| {
            let q: Vec<f64> = ranges
                .iter()
                .map(|&(lo, hi)| lo + uniform() * (hi - lo))
                .collect();
            let qd: Vec<f64> = (0..nv).map(|_| 2.0 * uniform() - 1.0).collect();
            let qdd: Vec<f64> = (0..nv).map(|_| 2.0 * uniform() - 1.0).collect();
            (q, qd, qdd)
        })
        .collect()
}

/// The base parameters of a model: which columns of the regressor are
/// independent, and how the standard parameters combine into them.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParams {
    /// Regressor columns (standard parameter indices) of the base
    /// parameters, ascending.
    pub columns: Vec<usize>,
    /// `β = map · π`: one row per base parameter over the standard ones.
    pub map: Vec<Vec<f64>>,
    /// Each base parameter as a readable combination, e.g. `Izz_0 + 0.5·m_1`.
    pub names: Vec<String>,
}

impl BaseParams {
    /// Number of base parameters.
    pub fn count(&self) -> usize {
        self.columns.len()
    }

    /// The base parameters `β = map · π` of the standard parameters `π`.
    pub fn of(&self, params: &[f64]) -> Vec<f64> {
        self.map
            .iter()
            .map(|row| row.iter().zip(params).map(|(a, p)| a * p).sum())
            .collect()
    }
}

/// The base parameters from the stacked regressor `stacked` (rows: states ×
/// joints, one column per standard parameter), by QR with column pivoting.
/// The first `r` pivot columns (`r` the numerical rank,
/// [`BASE_PARAM_THRESHOLD`]) are the base parameters; every other column `d`
/// is `Y_b k_d` and adds `k_d π_d` to them.
pub fn base_params_of(stacked: &DMatrix<f64>) -> BaseParams {
    let p = stacked.ncols();
    let qr = stacked.clone().col_piv_qr();
    let r = qr.r();
    // Column order of the factorisation: entry j is the original column at position j.
    let mut order = DMatrix::<f64>::from_fn(1, p, |_, k| k as f64);
    qr.p().permute_columns(&mut order);
    let order: Vec<usize> = order.iter().map(|&x| x as usize).collect();
    let largest = if r.nrows() > 0 && p > 0 {
        r[(0, 0)].abs()
    } else {
        0.0
    };
    let rank = (0..p.min(r.nrows()))
        .take_while(|&j| r[(j, j)].abs() > BASE_PARAM_THRESHOLD * largest)
        .count();
    // Dependent columns in terms of the base ones: K = R11⁻¹ R12.
    let r11 = r.view((0, 0), (rank, rank)).into_owned();
    let r12 = r.view((0, rank), (rank, p - rank)).into_owned();
    let k = r11
        .solve_upper_triangular(&r12)
        .unwrap_or_else(|| DMatrix::zeros(rank, p - rank));
    let mut map = vec![vec![0.0; p]; rank];
    for (j, row) in map.iter_mut().enumerate() {
        row[order[j]] = 1.0;
        for m in 0..p - rank {
            let mut v = k[(j, m)];
            // Rounding-level coefficients are zero (their columns are
            // independent of this one) and near-integers are integers.
            if (v - v.round()).abs() < 1e-9 {
                v = v.round();
            }
            if v.abs() > 1e-9 {
                row[order[rank + m]] = v;
            }
        }
    }
    // Base parameters in the order of the standard ones they stand for.
    let mut idx: Vec<usize> = (0..rank).collect();
    idx.sort_by_key(|&j| order[j]);
    let columns: Vec<usize> = idx.iter().map(|&j| order[j]).collect();
    let map: Vec<Vec<f64>> = idx.iter().map(|&j| map[j].clone()).collect();
    let names = map.iter().map(|row| combination_name(row)).collect();
    BaseParams {
        columns,
        map,
        names,
    }
}

/// `Izz_0 + 0.5·m_1 - mcx_2`: a row of the base map in words.
fn combination_name(row: &[f64]) -> String {
    let mut text = String::new();
    for (k, &v) in row.iter().enumerate().filter(|&(_, &v)| v != 0.0) {
        let name = param_name(k);
        let term = match (text.is_empty(), v) {
            (true, 1.0) => name,
            (true, -1.0) => format!("-{name}"),
            (true, v) => format!("{v:.6}·{name}"),
            (false, 1.0) => format!(" + {name}"),
            (false, -1.0) => format!(" - {name}"),
            (false, v) if v < 0.0 => format!(" - {:.6}·{name}", -v),
            (false, v) => format!(" + {v:.6}·{name}"),
        };
        text.push_str(&term);
    }
    text
}
