//! Kinetic and potential energy, body by body in O(n) (not through `M`).

use nalgebra::Vector3;
use symdyn_model::Model;

use crate::algebra::{Transform, dot, mv, vadd, vconst, vscale, vzero};
use crate::scalar::Scalar;
use crate::spatial::{Inertia, Motion};
use crate::workspace::Arena;

/// `T = ½ Σ_b v_b · (I_b v_b) + ½ Σ_k a_k q̇_k²` from the bodies' velocities
/// (body coordinates, [`crate::rnea::velocities`]) and, for the joints'
/// armature `a` ([`crate::crba::add_armature`]; the term is absent without
/// any), the joint velocities `qd`: `½ q̇ᵀ M q̇` with `M` from [`crate::crba`].
pub fn kinetic_energy<S: Scalar, A: Arena>(
    model: &Model,
    v: &[Motion<S>],
    qd: &[S],
    mut inertia: impl FnMut(usize) -> Inertia<S>,
) -> S {
    // Every body's term first, then their sum (the order of the emitted statements).
    let n = model.bodies();
    let mut terms = A::buf(n, S::zero());
    let terms = &mut terms.as_mut()[..n];
    for (i, (vi, t)) in v.iter().zip(terms.iter_mut()).enumerate() {
        let momentum = inertia(i).mul_motion(vi);
        *t = vi.dot(&momentum);
    }
    let mut sum = terms.iter().fold(S::zero(), |acc, &t| acc + t);
    crate::crba::add_armature(model, |k, a| {
        let aqd = S::constant(a) * qd[k];
        let t = aqd * qd[k];
        sum = sum + t;
    });
    S::constant(0.5) * sum
}

/// `U = −gᵀ Σ_b (m_b p_b + R_b h_b)`: the first moment of mass in base
/// coordinates, from the bodies' base poses.
pub fn potential_energy<S: Scalar>(
    model: &Model,
    pose: &[Transform<S>],
    mut inertia: impl FnMut(usize) -> Inertia<S>,
    gravity: &Vector3<f64>,
) -> S {
    let mut moment = vzero();
    for (i, x) in pose.iter().enumerate().take(model.bodies()) {
        let c = inertia(i);
        let mp = vscale(c.mass, &x.p);
        let rh = mv(&x.r, &c.first_moment);
        let t = vadd(&mp, &rh);
        moment = vadd(&moment, &t);
    }
    dot(&vconst(&(-gravity)), &moment)
}
