//! The centroidal momentum matrix of a floating base (Orin & Goswami), from
//! the base rows of the mass matrix: `symdyn_algorithms::centroidal` on graph
//! handles.

use symdyn_algorithms::centroidal as generic;

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::scalar::Sym;

/// `A_G(q)`, row-major `6 × nv`, from `m` = [`crate::crba::mass_matrix`] of a
/// floating-base model (joint 0 the free-flyer).
///
/// # Panics
/// If joint 0 is not a free-flyer.
pub fn centroidal_momentum_matrix(sm: &mut SymModel, m: &[Vec<Id>]) -> Vec<Id> {
    assert!(
        sm.model.is_floating(),
        "the centroidal momentum matrix is generated for a floating base"
    );
    let nv = sm.model.nv();
    let base = sm.pose[0];
    let flat: Vec<Sym> = m.iter().flatten().map(|&x| Sym(x)).collect();
    let mut out = vec![Sym(sm.g.zero()); 6 * nv];
    sm.g.scope(|| generic::centroidal_momentum_matrix(&base, &flat, nv, &mut out));
    out.into_iter().map(|s| s.0).collect()
}
