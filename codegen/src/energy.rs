//! Symbolic kinetic and potential energy: `symdyn_algorithms::energy` on
//! graph handles.

use nalgebra::Vector3;
use symdyn_algorithms::{Heap, Transform, energy as generic};

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::rnea::velocities;
use crate::scalar::{Sym, syms};

/// `T = ½ Σ_b v_b · (I_b v_b) + ½ Σ_k a_k q̇_k²` (the joints' armature): O(n), not via M.
pub fn kinetic_energy(sm: &mut SymModel) -> Id {
    let qd = sm.qd.clone();
    let v = velocities(sm, &qd);
    let (model, params) = (sm.model, sm.params);
    let qd = syms(&qd);
    sm.g.scope(|| {
        generic::kinetic_energy::<Sym, Heap>(model, &v, &qd, |i| {
            SymModel::inertia_sym(model, params, i)
        })
    })
    .0
}

/// `U = −gᵀ Σ_b (m_b p_b + R_b h_b)`: the first moment of mass in base coordinates.
pub fn potential_energy(sm: &mut SymModel, gravity: &Vector3<f64>) -> Id {
    let pose: Vec<Transform<Sym>> = sm.pose.clone();
    let (model, params) = (sm.model, sm.params);
    sm.g.scope(|| {
        generic::potential_energy(
            model,
            &pose,
            |i| SymModel::inertia_sym(model, params, i),
            gravity,
        )
    })
    .0
}
