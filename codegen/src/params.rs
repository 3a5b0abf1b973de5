//! The one accessor of the bodies' inertial parameters, [`SymModel::inertia`].
//!
//! Every symbolic algorithm reads a body's mass, first moment and rotational
//! inertia through it, never from the [`Model`](symdyn_model::Model) directly,
//! so whether those are constants folded into the code or inputs of the
//! generated functions is decided here alone.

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
        }
    }
}
