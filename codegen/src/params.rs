//! The one accessor of the bodies' inertial parameters, [`SymModel::inertia`].
//!
//! Every symbolic algorithm reads a body's mass, first moment and rotational
//! inertia through it, never from the [`Model`](symdyn_model::Model) directly,
//! so whether those are constants folded into the code or inputs of the
//! generated functions is decided here alone.
//!
//! As inputs, body `b` (moving bodies in model order, fixed joints merged)
//! has the 10 parameters `params[10 b .. 10 b + 10]`,
//! `[m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`, with the inertia
//! about the body frame's origin in body axes (Pinocchio's order).

use symdyn_model::Model;

use crate::signature::Arg;

use crate::kinematics::SymModel;
use crate::spatial::SymInertia;
use crate::sym::SymOps;

/// Where the inertial parameters of the bodies come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum InertialParams {
    /// The model's (URDF) values, folded into the emitted code as constants.
    #[default]
    Constants,
    /// Inputs: the `params` argument of the emitted function.
    Inputs,
}

/// The model's inertial parameters in the order of [`InertialParams::Inputs`].
pub fn model_params(model: &Model) -> Vec<f64> {
    let mut out = Vec::with_capacity(10 * model.bodies());
    for j in &model.joints {
        let i = &j.inertia;
        let h = i.com * i.mass;
        let io = i.inertia_about_origin();
        out.extend([
            i.mass,
            h[0],
            h[1],
            h[2],
            io[(0, 0)],
            io[(0, 1)],
            io[(1, 1)],
            io[(0, 2)],
            io[(1, 2)],
            io[(2, 2)],
        ]);
    }
    out
}

/// The name of parameter `k`, e.g. `m_2` or `Ixx_0` (body index after the underscore).
pub fn param_name(k: usize) -> String {
    const NAMES: [&str; 10] = [
        "m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz",
    ];
    format!("{}_{}", NAMES[k % 10], k / 10)
}

impl SymModel<'_> {
    /// The spatial inertia of body `i` about its frame's origin.
    pub fn inertia(&mut self, i: usize) -> SymInertia {
        match self.params {
            InertialParams::Constants => {
                let inertia = &self.model.joints[i].inertia;
                let g = &mut self.g;
                SymInertia {
                    mass: g.constant(inertia.mass),
                    first_moment: g.v3c(&(inertia.com * inertia.mass)),
                    rotational: g.m3c(&inertia.inertia_about_origin()),
                }
            }
            InertialParams::Inputs => {
                let g = &mut self.g;
                let p: Vec<_> = (0..10)
                    .map(|k| g.input(Arg::Params.id(), 10 * i + k))
                    .collect();
                SymInertia {
                    mass: p[0],
                    first_moment: [p[1], p[2], p[3]],
                    rotational: [[p[4], p[5], p[7]], [p[5], p[6], p[8]], [p[7], p[8], p[9]]],
                }
            }
        }
    }
}

/// Relative threshold of the base-parameter rank: a pivot of the
/// column-pivoted QR of the stacked regressor counts when it is above this
/// fraction of the largest. Identifiable parameters of real robots stay
/// many orders above it; linear dependencies fall to rounding level (≈1e-15).
pub const BASE_PARAM_THRESHOLD: f64 = 1e-9;

/// The base parameters from the regressor `y` (nv × 10·bodies, row-major):
/// `y` is evaluated at fixed pseudo-random states (within the joint limits,
/// velocities and accelerations of unit scale), stacked, and factorised by
/// QR with column pivoting. The first `r` pivot columns (`r` the numerical
/// rank, [`BASE_PARAM_THRESHOLD`]) are the base parameters; every other
/// column `d` is `Y_b k_d` and adds `k_d π_d` to them.
pub fn base_params(sm: &SymModel, y: &[crate::expr::Id]) -> crate::functions::BaseParams {
    use nalgebra::DMatrix;
    let (nv, p) = (sm.model.nv(), 10 * sm.model.bodies());
    let samples = (4 * p).div_ceil(nv.max(1)).max(8);
    let ranges: Vec<(f64, f64)> = sm
        .model
        .independent_joints()
        .map(|j| (j.lower.max(-3.0), j.upper.min(3.0)))
        .collect();
    // A small deterministic generator: the emitted constants must not
    // depend on anything but the model.
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut stacked = DMatrix::<f64>::zeros(samples * nv, p);
    for s in 0..samples {
        let q: Vec<f64> = ranges
            .iter()
            .map(|&(lo, hi)| lo + uniform() * (hi - lo))
            .collect();
        let qd: Vec<f64> = (0..nv).map(|_| 2.0 * uniform() - 1.0).collect();
        let qdd: Vec<f64> = (0..nv).map(|_| 2.0 * uniform() - 1.0).collect();
        let values = sm.g.eval(y, |input| match Arg::from_id(input.arg) {
            Arg::Q => q[input.index as usize],
            Arg::Qd => qd[input.index as usize],
            Arg::Qdd => qdd[input.index as usize],
            Arg::Tau | Arg::Params => unreachable!("the regressor reads q, qd, qdd"),
        });
        for i in 0..nv {
            for k in 0..p {
                stacked[(s * nv + i, k)] = values[i * p + k];
            }
        }
    }
    let qr = stacked.col_piv_qr();
    let r = qr.r();
    // Column order of the factorisation: entry j is the original column at position j.
    let mut order = DMatrix::<f64>::from_fn(1, p, |_, k| k as f64);
    qr.p().permute_columns(&mut order);
    let order: Vec<usize> = order.iter().map(|&x| x as usize).collect();
    let largest = r[(0, 0)].abs();
    let rank = (0..p.min(r.nrows()))
        .take_while(|&j| r[(j, j)].abs() > BASE_PARAM_THRESHOLD * largest)
        .count();
    // Dependent columns in terms of the base ones: K = R11⁻¹ R12.
    let r11 = r.view((0, 0), (rank, rank)).into_owned();
    let r12 = r.view((0, rank), (rank, p - rank)).into_owned();
    let k = r11
        .solve_upper_triangular(&r12)
        .expect("R11 is non-singular at the numerical rank");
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
    let names = map
        .iter()
        .map(|row| {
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
        })
        .collect();
    crate::functions::BaseParams {
        columns,
        map,
        names,
    }
}
