//! The Coriolis matrix for any velocity coordinates, a floating base's
//! body-frame twist included (where the Christoffel symbols of `M` do not
//! apply, because `q̇ ≠ v`): the body-level factorisation of Echeverri,
//! Wensing et al., `C = Σ_b J_bᵀ (I_b J̇_b + B(v_b) J_b)` with
//! `B(v) s = ½ (v ×* (I s) − I (v × s) + s ×* (I v))`, so that `C v` is the
//! bias without gravity and `Ṁ − 2C` is skew-symmetric. Each body's Jacobian
//! columns (and their rates `ᵇX_j (v_j × S_j)`) are taken in its own
//! coordinates, walking up the tree: `O(n d²)` for tree depth `d`.

use symdyn_model::{Model, RigidTransform};

use crate::algebra::{Transform, vscale};
use crate::joint::{JointModel, JointView};
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Motion};
use crate::workspace::Arena;

/// `I ṡ + B(v) s`.
fn column_force<S: Scalar>(
    inertia: &Inertia<S>,
    v: &Motion<S>,
    s: &Motion<S>,
    sdot: &Motion<S>,
) -> Force<S> {
    let zero = Force::zero();
    let is = inertia.mul_motion(s);
    let iv = inertia.mul_motion(v);
    let vxs = v.cross(s);
    let ivxs = inertia.mul_motion(&vxs);
    let a = v.add_cross_force(&zero, &is);
    let ac = s.add_cross_force(&a, &iv);
    let b = ac.sub(&ivxs);
    let half = S::constant(0.5);
    let b = Force {
        angular: vscale(half, &b.angular),
        linear: vscale(half, &b.linear),
    };
    inertia.mul_motion(sdot).add(&b)
}

/// `C(q, v)` into `c` (row-major `nv × nv`) from the parent → body
/// transforms `local`, the bodies' velocities `vel`
/// ([`crate::rnea::velocities`]) and each body's inertia. A mimic joint's
/// column adds to its source's, times the multiplier.
pub fn coriolis_matrix<S: Scalar, A: Arena>(
    model: &Model,
    local: &[Transform<S>],
    vel: &[Motion<S>],
    mut inertia: impl FnMut(usize) -> Inertia<S>,
    c: &mut [S],
) {
    let nv = model.nv();
    for e in c.iter_mut() {
        *e = S::zero();
    }
    // (coordinate, factor, J column, J̇ column) of the current body, body coordinates.
    let columns: usize = model
        .joints
        .iter()
        .map(|j| JointView::new(j).columns())
        .sum();
    let mut cols = A::buf(columns, (0usize, 1.0f64, Motion::zero(), Motion::zero()));
    let cols = cols.as_mut();
    for i in 0..model.bodies() {
        let inertia = inertia(i);
        let mut n = 0;
        // Pose of body i in the frame of body j, walking up from j = i.
        let mut t = Transform::constant(&RigidTransform::identity());
        let mut j = i;
        loop {
            let view = JointView::new(&model.joints[j]);
            for col in 0..view.columns() {
                let s = view.model.column(col);
                let (k, a) = view.driver(col);
                let sdot = vel[j].cross(&s);
                cols[n] = (k, a, t.inv_act_motion(&s), t.inv_act_motion(&sdot));
                n += 1;
            }
            let Some(p) = model.joints[j].parent else {
                break;
            };
            t = local[j].compose(&t);
            j = p;
        }
        for &(kb, ab, sb, sdb) in &cols[..n] {
            let f = column_force(&inertia, &vel[i], &sb, &sdb);
            for &(ka, aa, sa, _) in &cols[..n] {
                let e = sa.dot(&f);
                let ke = if aa * ab == 1.0 {
                    e
                } else {
                    S::constant(aa * ab) * e
                };
                c[ka * nv + kb] = c[ka * nv + kb] + ke;
            }
        }
    }
}
