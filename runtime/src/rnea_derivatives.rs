//! Analytical derivatives of inverse dynamics, `∂τ/∂q` and `∂τ/∂q̇`, by the
//! recursions of Carpentier & Mansard (RSS 2018):
//! `symdyn_algorithms::rnea_derivatives` (whose module documentation
//! derives them, and which the generator also lowers), run on `f64` with
//! stack arenas, so nothing allocates.
//!
//! The generator picks, per robot, the frame and the form of a joint's own
//! rows that fold to the fewest operations; here the form is fixed,
//! [`Formulation::ROOT`]: each root subtree in its root body's frame, which
//! every tree has, and a joint's own rows paired with the non-rigid part of
//! the force change. Every formulation is exact; they differ by rounding.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::floating::{VelocityMatrix, VelocityVector};
use crate::robot::{JointMatrix, JointVector};
use symdyn_algorithms::rnea_derivatives::{self as generic, Outputs};
use symdyn_algorithms::{BodyInertia, Formulation, Inertia, Placements, Stack};
use symdyn_model::{Model, Motion, SpatialInertia};

/// Inverse dynamics and its derivatives at one state.
#[derive(Clone, Debug, PartialEq)]
pub struct RneaDerivatives<const N: usize> {
    /// `τ = ID(q, q̇, q̈)`.
    pub tau: JointVector<N>,
    /// `∂τ/∂q`, `[(i, j)] = ∂τ_i/∂q_j`.
    pub dtau_dq: JointMatrix<N>,
    /// `∂τ/∂q̇`.
    pub dtau_dqd: JointMatrix<N>,
    /// `∂τ/∂q̈ = M(q)`.
    pub mass_matrix: JointMatrix<N>,
}

/// Inverse dynamics and its derivatives at one state of a model with joints
/// of any size (a floating base), `∂/∂q` in the tangent space.
#[derive(Clone, Debug, PartialEq)]
pub struct FloatingRneaDerivatives<const NV: usize> {
    /// `τ = ID(q, v, v̇)`.
    pub tau: VelocityVector<NV>,
    /// `∂τ/∂q` in the tangent space: column `j` is `d/dε τ(integrate(q, ε e_j), v, v̇)`
    /// at `ε = 0` ([`crate::free_flyer::integrate`]), `NV × NV`.
    pub dtau_dq: VelocityMatrix<NV>,
    /// `∂τ/∂v`.
    pub dtau_dv: VelocityMatrix<NV>,
    /// `∂τ/∂v̇ = M(q)`.
    pub mass_matrix: VelocityMatrix<NV>,
}

/// The rate of change `İ = v ×* I − I v×` of a base-frame inertia moving
/// with velocity `v`, as a massless spatial inertia
/// (`symdyn_algorithms`' `Inertia::rate`).
pub fn inertia_rate(inertia: &SpatialInertia, v: &Motion) -> SpatialInertia {
    let c = Inertia {
        mass: inertia.mass,
        first_moment: inertia.first_moment.into(),
        rotational: core::array::from_fn(|i| core::array::from_fn(|j| inertia.rotational[(i, j)])),
    };
    let v = symdyn_algorithms::Motion {
        angular: v.angular.into(),
        linear: v.linear.into(),
    };
    let r = c.rate(&v);
    SpatialInertia {
        mass: r.mass,
        first_moment: r.first_moment.into(),
        rotational: Matrix3::from_fn(|i, j| r.rotational[i][j]),
    }
}

/// `(τ, [∂τ/∂q, ∂τ/∂v, M])` of a model with `NQ` configuration and `NV`
/// velocity coordinates, in [`Formulation::ROOT`], on the stack.
fn derivatives<const NQ: usize, const NV: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &SVector<f64, NQ>,
    v: &SVector<f64, NV>,
    a: &SVector<f64, NV>,
) -> (SVector<f64, NV>, [SMatrix<f64, NV, NV>; 3]) {
    assert_eq!(model.nq(), NQ, "model nq does not match NQ");
    assert_eq!(model.nv(), NV, "model nv does not match NV");
    assert!(
        model.mimic_joints().next().is_none(),
        "the generic algorithms model independent joints only"
    );
    let x = Placements::<f64, Stack<NV>>::new(model, q.as_slice());
    let mut tau = SVector::<f64, NV>::zeros();
    let mut m = [SMatrix::<f64, NV, NV>::zeros(); 3];
    let [dq, dv, mass] = &mut m;
    generic::rnea_derivatives::<f64, Stack<NV>>(
        model,
        &x.local,
        |i| BodyInertia::of(model, i),
        v.as_slice(),
        a.as_slice(),
        gravity,
        Formulation::ROOT,
        Outputs {
            dtau_dq: dq.as_mut_slice(),
            dtau_dqd: dv.as_mut_slice(),
            tau: Some(tau.as_mut_slice()),
            mass_matrix: Some(mass.as_mut_slice()),
        },
    );
    // Filled row-major; nalgebra stores column-major.
    (tau, m.map(|x| x.transpose()))
}

/// `τ = ID(q, q̇, q̈)` with `∂τ/∂q`, `∂τ/∂q̇` and `M(q)`, in `O(N d)` for
/// tree depth `d`. No allocation.
///
/// # Panics
/// If `model.nq()` or `model.nv()` is not `N`, or the model has mimic joints.
pub fn rnea_derivatives<const N: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &JointVector<N>,
    qd: &JointVector<N>,
    qdd: &JointVector<N>,
) -> RneaDerivatives<N> {
    let (tau, [dtau_dq, dtau_dqd, mass_matrix]) = derivatives(model, gravity, q, qd, qdd);
    RneaDerivatives {
        tau,
        dtau_dq,
        dtau_dqd,
        mass_matrix,
    }
}

/// [`rnea_derivatives`] for joints of any size, the floating-base reference
/// (conventions of [`crate::free_flyer`]; gravity in the world frame): one
/// motion `S_j` per velocity coordinate, a free-flyer's columns its unit
/// twists in the base frame (`integrate` moves the base by `exp` of a
/// base-frame twist). No allocation.
///
/// # Panics
/// If `model.nq() != NQ`, `model.nv() != NV`, or the model has mimic joints.
pub fn floating_rnea_derivatives<const NQ: usize, const NV: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &SVector<f64, NQ>,
    v: &VelocityVector<NV>,
    a: &VelocityVector<NV>,
) -> FloatingRneaDerivatives<NV> {
    let (tau, [dtau_dq, dtau_dv, mass_matrix]) = derivatives(model, gravity, q, v, a);
    FloatingRneaDerivatives {
        tau,
        dtau_dq,
        dtau_dv,
        mass_matrix,
    }
}
