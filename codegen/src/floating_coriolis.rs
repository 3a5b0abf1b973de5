//! The Coriolis matrix for any velocity coordinates, a floating base's
//! body-frame twist included (where the Christoffel symbols of `M` do not
//! apply, because `q̇ ≠ v`): the body-level factorisation of Echeverri,
//! Wensing et al., `C = Σ_b J_bᵀ (I_b J̇_b + B(v_b) J_b)` with
//! `B(v) s = ½ (v ×* (I s) − I (v × s) + s ×* (I v))`, so that `C v` is the
//! bias without gravity and `Ṁ − 2C` is skew-symmetric. The algorithm is
//! `symdyn_algorithms::coriolis`, which the runtime's
//! `floating::coriolis_matrix` runs on f64.

use symdyn_algorithms::{Heap, Motion, Transform, coriolis as generic};

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::rnea::velocities;
use crate::scalar::Sym;

/// `C(q, v)`, row-major `nv × nv`: `symdyn_algorithms::coriolis` on graph handles.
pub fn coriolis_matrix(sm: &mut SymModel) -> Vec<Id> {
    let (model, params) = (sm.model, sm.params);
    let qd = sm.qd.clone();
    let vel: Vec<Motion<Sym>> = velocities(sm, &qd);
    let local: Vec<Transform<Sym>> = sm.local.clone();
    let mut c = vec![Sym(sm.g.zero()); model.nv() * model.nv()];
    sm.g.scope(|| {
        generic::coriolis_matrix::<Sym, Heap>(
            model,
            &local,
            &vel,
            |i| SymModel::inertia_sym(model, params, i),
            &mut c,
        )
    });
    c.into_iter().map(|x| x.0).collect()
}
