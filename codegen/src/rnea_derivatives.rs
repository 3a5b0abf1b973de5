//! Symbolic analytical derivatives of inverse dynamics, `∂τ/∂q` and `∂τ/∂q̇`:
//! the recursions of Carpentier & Mansard (RSS 2018),
//! `symdyn_algorithms::rnea_derivatives` (whose module documentation
//! derives them), run on graph handles. Each entry is one or two pairings of
//! a per-joint motion with a per-subtree force, where forward-mode
//! differentiation of the body-frame RNE carries every entry from frame to
//! frame; [`crate::functions`] emits whichever has fewer operations.

use nalgebra::Vector3;
use symdyn_algorithms::rnea_derivatives::{self as generic, Outputs};
use symdyn_algorithms::{BodyInertia, Formulation, Heap, OwnRow, Transform};
use symdyn_model::Model;

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::params::InertialParams;
use crate::scalar::{Sym, syms};

/// `(∂τ/∂q, ∂τ/∂q̇)` of `τ = ID(q, q̇, q̈)` under `gravity`, each nv × nv
/// row-major (on a fixed base `q` and `q̇` have the same size; on a floating
/// base `∂/∂q` is taken in the tangent space of `integrate`, column `j`
/// `d/dε τ(integrate(q, ε e_j))`). `qd`, `qdd` are velocity-sized ids
/// (zeros give the derivatives of gravity, or of the bias forces).
///
/// Every trunk depth ([`Formulation::depth`], up to 4) is built, with each
/// form of the diagonal ([`OwnRow`]), and the one with the fewest operations
/// kept; the others stay in the graph as dead nodes.
pub fn rnea_derivatives(
    sm: &mut SymModel,
    qd: &[Id],
    qdd: &[Id],
    gravity: &Vector3<f64>,
) -> (Vec<Id>, Vec<Id>) {
    let local: Vec<Transform<Sym>> = sm.local.clone();
    let (model, params) = (sm.model, sm.params);
    let nv = model.nv();
    let (qd, qdd) = (syms(qd), syms(qdd));
    let mut best: Option<(usize, Vec<Id>)> = None;
    for depth in depths(model) {
        for own_row in [OwnRow::NonRigid, OwnRow::Whole] {
            let mut out = vec![Sym(sm.g.zero()); 2 * nv * nv];
            let (dq, dqd) = out.split_at_mut(nv * nv);
            sm.g.scope(|| {
                generic::rnea_derivatives::<Sym, Heap>(
                    model,
                    &local,
                    |i| body_inertia(model, params, i),
                    &qd,
                    &qdd,
                    gravity,
                    Formulation { depth, own_row },
                    Outputs {
                        dtau_dq: dq,
                        dtau_dqd: dqd,
                        tau: None,
                        mass_matrix: None,
                    },
                )
            });
            let out: Vec<Id> = out.iter().map(|x| x.0).collect();
            let ops = sm.g.op_count(&out).total();
            if best.as_ref().is_none_or(|(b, _)| ops < *b) {
                best = Some((ops, out));
            }
        }
    }
    let mut dq = best.expect("at least depth 0").1;
    let dqd = dq.split_off(nv * nv);
    (dq, dqd)
}

/// Body `i`'s inertia for the generic recursions: constants are moved
/// through the centre of mass, inputs by the general form.
pub(crate) fn body_inertia(
    model: &Model,
    params: InertialParams,
    i: usize,
) -> BodyInertia<'_, Sym> {
    BodyInertia {
        scalars: SymModel::inertia_sym(model, params, i),
        constant: (params == InertialParams::Constants).then(|| &model.joints[i].inertia),
    }
}

/// Trunk depths tried by [`rnea_derivatives`] (and the composite Coriolis
/// matrix), bounded because each try builds the whole graph. On the UR5e and
/// the Panda depth 0 or 1 wins and every depth beyond 3 costs more than
/// depth 0 (up to 1.8×).
pub(crate) fn depths(model: &Model) -> core::ops::Range<usize> {
    const MAX_FRAME_DEPTH: usize = 4;
    0..generic::longest_trunk(model).min(MAX_FRAME_DEPTH)
}
