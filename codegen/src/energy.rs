//! Symbolic kinetic and potential energy.

use nalgebra::Vector3;

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::rnea::velocities;
use crate::sym::SymOps;

/// `T = ½ Σ_b v_b · (I_b v_b)`: O(n), not via M.
pub fn kinetic_energy(sm: &mut SymModel) -> Id {
    let qd = sm.qd.clone();
    let v = velocities(sm, &qd);
    let mut terms = Vec::new();
    for (i, vi) in v.iter().enumerate() {
        let inertia = sm.inertia(i);
        let g = &mut sm.g;
        let momentum = inertia.mul_motion(g, vi);
        terms.push(vi.dot(g, &momentum));
    }
    let g = &mut sm.g;
    let s = g.sum(terms);
    let half = g.constant(0.5);
    g.mul(half, s)
}

/// `U = −gᵀ Σ_b (m_b p_b + R_b h_b)`: the first moment of mass in base coordinates.
pub fn potential_energy(sm: &mut SymModel, gravity: &Vector3<f64>) -> Id {
    let mut moment = sm.g.v3zero();
    for i in 0..sm.model.bodies() {
        let inertia = sm.inertia(i);
        let pose = sm.pose[i];
        let g = &mut sm.g;
        let mp = g.vscale(inertia.mass, &pose.p);
        let rh = g.mv(&pose.r, &inertia.first_moment);
        let t = g.vadd(&mp, &rh);
        moment = g.vadd(&moment, &t);
    }
    let minus_g = sm.g.v3c(&(-gravity));
    sm.g.dot(&minus_g, &moment)
}
