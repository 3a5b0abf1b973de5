//! Kinetic and potential energy, from the bodies' motion rather than from
//! `M(q)`: an independent check of the mass matrix and of `g = ∂U/∂q`.

use nalgebra::Vector3;

use crate::robot::JointVector;
use symdyn_model::Model;

/// Kinetic energy `T = ½ Σ_b v_bᵀ I_b v_b`, summed over the bodies' spatial
/// velocities (one forward pass, `O(N)`); equals `½ q̇ᵀ M q̇`.
///
/// # Panics
/// If `model.dof() != N`.
pub fn kinetic_energy<const N: usize>(
    model: &Model,
    q: &JointVector<N>,
    qd: &JointVector<N>,
) -> f64 {
    assert_eq!(model.dof(), N, "model DoF does not match N");
    crate::floating::kinetic_energy::<N, N>(model, q, qd)
}

/// Potential energy `U(q) = −Σ_b m_b gᵀ c_b`, with `c_b` body `b`'s centre of
/// mass in base coordinates and `gravity` the acceleration in base coordinates.
/// Its zero is a body mass at the base origin (the plane through it normal
/// to `g`); only differences of `U` are physical.
///
/// # Panics
/// If `model.dof() != N`.
pub fn potential_energy<const N: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &JointVector<N>,
) -> f64 {
    assert_eq!(model.dof(), N, "model DoF does not match N");
    crate::floating::potential_energy::<N, N>(model, gravity, q)
}
