//! Symbolic recursive Newton-Euler: inverse dynamics, gravity, bias forces,
//! and the generalised momentum.
//!
//! Body-frame formulation (Featherstone, RBDA §5.3), the same loop as the
//! runtime's `rnea` over the same names: a forward pass per body
//! (`v_i = X⁻¹ v_λ + S q̇`, `a_i = X⁻¹ a_λ + S q̈ + v_i × S q̇`,
//! `f_i = I_i a_i + v_i ×* I_i v_i`) with gravity entering as the base
//! acceleration `−g`, and a backward pass (`τ_i = Sᵀ f_i`, `f_λ += X f_i`).
//! With symbolic `q̇` and `q̈` this is O(n) expressions; zero `q̇`/`q̈` fold
//! away, leaving gravity alone. The algorithm is `symdyn_algorithms::rnea`,
//! run on graph handles.

use nalgebra::Vector3;
use symdyn_algorithms::{Heap, Motion, Transform, rnea as generic};

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::scalar::{Sym, syms};

/// Spatial velocity of every body frame, body coordinates.
pub fn velocities(sm: &mut SymModel, qd: &[Id]) -> Vec<Motion<Sym>> {
    let local: Vec<Transform<Sym>> = sm.local.clone();
    let (model, qd) = (sm.model, syms(qd));
    sm.g.scope(|| generic::velocities::<Sym, Heap>(model, &local, &qd).v)
}

/// `τ = ID(q, q̇, q̈)` under `gravity`; pass zero ids for `q̇`/`q̈` to get
/// gravity or bias forces.
pub fn rnea(sm: &mut SymModel, qd: &[Id], qdd: &[Id], gravity: &Vector3<f64>) -> Vec<Id> {
    let local: Vec<Transform<Sym>> = sm.local.clone();
    let (model, params) = (sm.model, sm.params);
    let (qd, qdd) = (syms(qd), syms(qdd));
    let mut tau = vec![Sym(sm.g.zero()); model.nv()];
    sm.g.scope(|| {
        generic::rnea::<Sym, Heap>(
            model,
            &local,
            |i| SymModel::inertia_sym(model, params, i),
            &qd,
            &qdd,
            gravity,
            &mut tau,
        )
    });
    tau.into_iter().map(|t| t.0).collect()
}

/// Generalised momentum `p = M(q) q̇` in O(n).
pub fn generalized_momentum(sm: &mut SymModel, qd: &[Id]) -> Vec<Id> {
    let local: Vec<Transform<Sym>> = sm.local.clone();
    let (model, params) = (sm.model, sm.params);
    let qd = syms(qd);
    let mut p = vec![Sym(sm.g.zero()); model.nv()];
    sm.g.scope(|| {
        generic::generalized_momentum::<Sym, Heap>(
            model,
            &local,
            |i| SymModel::inertia_sym(model, params, i),
            &qd,
            &mut p,
        )
    });
    p.into_iter().map(|t| t.0).collect()
}
