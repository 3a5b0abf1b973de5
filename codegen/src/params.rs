//! The one accessor of the bodies' inertial parameters, [`SymModel::inertia_sym`].
//!
//! Every symbolic algorithm reads a body's mass, first moment and rotational
//! inertia through it, never from the [`symdyn_model::Model`] directly,
//! so whether those are constants folded into the code or inputs of the
//! generated functions is decided here alone.
//!
//! As inputs, body `b` (moving bodies in model order, fixed joints merged)
//! has the 10 parameters `params[10 b .. 10 b + 10]`,
//! `[m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`, with the inertia
//! about the body frame's origin in body axes (Pinocchio's order).

use crate::signature::Arg;

use symdyn_algorithms::Inertia;
use symdyn_model::Model;

use crate::kinematics::SymModel;
use crate::scalar::Sym;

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

/// The model's parameters, their names, the base-parameter threshold and
/// the base parameters' type: shared with the runtime (`symdyn_model::params`).
pub use symdyn_model::params::{BASE_PARAM_THRESHOLD, BaseParams, model_params, param_name};

impl SymModel<'_> {
    /// The spatial inertia of body `i` about its frame's origin, as handles
    /// into this model's graph ([`Self::inertia_sym`] in a scope of it).
    pub fn inertia(&mut self, i: usize) -> Inertia<Sym> {
        let (model, params) = (self.model, self.params);
        self.g.scope(|| Self::inertia_sym(model, params, i))
    }

    /// The spatial inertia of body `i` as handles, for the generic
    /// algorithms run inside [`crate::expr::Graph::scope`]; the model's constants,
    /// or the `params` inputs `[10 i, 10 i + 10)`.
    pub fn inertia_sym(model: &Model, params: InertialParams, i: usize) -> Inertia<Sym> {
        match params {
            InertialParams::Constants => Inertia::constant(&model.joints[i].inertia),
            InertialParams::Inputs => Inertia::from_parameters(&core::array::from_fn(|k| {
                Sym::input(Arg::Params.id(), 10 * i + k)
            })),
        }
    }
}

/// The base parameters from the regressor `y` (nv × 10·bodies, row-major):
/// `y` is evaluated at the fixed states of
/// [`symdyn_model::params::sample_states`] (within the joint limits,
/// velocities and accelerations of unit scale), stacked, and factorised by
/// [`symdyn_model::params::base_params_of`]: QR with column pivoting, rank at
/// [`BASE_PARAM_THRESHOLD`]. The runtime's generic regressor goes through the
/// same two functions.
pub fn base_params(sm: &SymModel, y: &[crate::expr::Id]) -> BaseParams {
    use nalgebra::DMatrix;
    let (nv, p) = (sm.model.nv(), 10 * sm.model.bodies());
    let states = symdyn_model::params::sample_states(sm.model);
    let mut stacked = DMatrix::<f64>::zeros(states.len() * nv, p);
    for (s, (q, qd, qdd)) in states.iter().enumerate() {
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
    symdyn_model::params::base_params_of(&stacked)
}
