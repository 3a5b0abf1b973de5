//! Symbolic composite-rigid-body algorithm: the joint-space mass matrix
//! (Featherstone, RBDA §6.2), as the runtime's `crba`: composite inertias
//! folded from the leaves (`I^c_λ += X I^c_i`), then each column's force
//! `F = I^c_i S_i` carried up the supporting joints and projected,
//! `M_ij = S_jᵀ X F`. With mimic joints the entries are those of the
//! reduced coordinates, `M_r = Sᵀ M S`: each body pair adds
//! `a_i a_j M_ij` to the entry of the coordinates driving it.

use symdyn_algorithms::{Heap, Transform, crba as generic};

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::scalar::Sym;

/// `M(q)`, row-major `nv × nv` (symmetric: `m[i][j]` and `m[j][i]` are one
/// node): `symdyn_algorithms::crba`, run on graph handles.
pub fn mass_matrix(sm: &mut SymModel) -> Vec<Vec<Id>> {
    let local: Vec<Transform<Sym>> = sm.local.clone();
    let (model, params) = (sm.model, sm.params);
    let nv = model.nv();
    let mut m = vec![Sym(sm.g.zero()); nv * nv];
    sm.g.scope(|| {
        generic::crba::<Sym, Heap>(
            model,
            &local,
            |i| SymModel::inertia_sym(model, params, i),
            &mut m,
        )
    });
    m.chunks(nv)
        .map(|row| row.iter().map(|x| x.0).collect())
        .collect()
}
