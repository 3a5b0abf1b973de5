//! The Coriolis matrix from subtree (composite) quantities, O(n·d)
//! expressions for n joints at depth d: the factorisation
//! `C = Σ_b J_bᵀ (I_b J̇_b + B(v_b) J_b)`, `B(v) s = ½ (v ×* (I s) − I (v × s) + s ×* (I v))`,
//! of [`crate::floating_coriolis`] (Echeverri, Wensing et al.), summed over
//! bodies before it is paired with the Jacobian columns, as Pinocchio's
//! `computeCoriolisMatrix` does.
//!
//! With every quantity in one frame fixed at this configuration (the
//! anchor of [`crate::rnea_derivatives`]), column `S_k` of a joint has the
//! rate `Ṡ_k = v_k × S_k` and entry `(i, k)` collects the bodies below both
//! joints, the subtree of the deeper one, `d`:
//! `C_ik = S_iᵀ (I^c_d Ṡ_k + B^c_d S_k)`. Per column that is one force
//! `F_k = I^c Ṡ_k + B^c S_k` for the rows of its own and its ancestors'
//! joints, and for the rows of its ancestors' joints from below
//! `C_ki = Ṡ_i · (I^c S_k) + S_i · (B^cᵀ S_k)`, with
//! `B^c S = ½ (İ^c S + S ×* h^c)`, `B^cᵀ S = ½ (İ^c S − S ×* h^c)` in terms of
//! the subtree inertia `I^c`, its rate `İ^c` and momentum `h^c`. On a fixed
//! base this is `½ ∂τ/∂q̇` of the RSS 2018 recursions: the same matrix as
//! the Christoffel and momentum forms.

use nalgebra::Vector3;
use symdyn_algorithms::rnea_derivatives::{Subtrees, frames};
use symdyn_algorithms::{Force, Heap, JointModel, JointView, Motion, Scalar, Transform};

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::rnea_derivatives::{body_inertia, depths};
use crate::scalar::{Sym, syms};

/// `C(q, q̇)` (or `C(q, v)` on a floating base), row-major `nv × nv`: each
/// root subtree in the frame of a body of its trunk, the depth with the
/// fewest operations kept (see [`crate::rnea_derivatives::rnea_derivatives`]).
pub fn coriolis_matrix(sm: &mut SymModel) -> Vec<Id> {
    let mut best: Option<(usize, Vec<Id>)> = None;
    for depth in depths(sm.model) {
        let c = in_trunk_frames(sm, depth);
        let ops = sm.g.op_count(&c).total();
        if best.as_ref().is_none_or(|(b, _)| ops < *b) {
            best = Some((ops, c));
        }
    }
    best.expect("at least depth 0").1
}

/// One velocity column of a body's joint in the anchor frame: `S`, its
/// rate `Ṡ = v × S` and the coordinate it drives with the factor (a mimic
/// joint's multiplier).
#[derive(Clone, Copy)]
struct Column {
    s: Motion<Sym>,
    s_rate: Motion<Sym>,
    coordinate: usize,
    factor: f64,
}

fn in_trunk_frames(sm: &mut SymModel, depth: usize) -> Vec<Id> {
    let (model, params) = (sm.model, sm.params);
    let (n, nv) = (model.bodies(), model.nv());
    let parents: Vec<Option<usize>> = (0..n).map(|i| model.joints[i].parent).collect();
    let local: Vec<Transform<Sym>> = sm.local.clone();
    let qd = syms(&sm.qd);
    sm.g.scope(|| {
        // Gravity plays no part in C; the base accelerations are unused.
        let (frame, _) = frames::<Sym, Heap>(model, &local, &Vector3::zeros(), depth);
        let mut cols: Vec<Vec<Column>> = Vec::with_capacity(n);
        let mut v: Vec<Motion<Sym>> = Vec::with_capacity(n);
        let mut bodies = Subtrees::<Sym, Heap>::new(n);
        for i in 0..n {
            let joint = JointView::new(&model.joints[i]);
            let inertia = body_inertia(model, params, i);
            let v_p = match parents[i] {
                Some(p) => v[p],
                None => Motion::zero(),
            };
            let pose = frame[i];
            let local: Vec<_> = (0..joint.columns())
                .map(|c| (joint.model.column(c), joint.driver(c)))
                .collect();
            let mut vi = v_p;
            let mut s_cols = Vec::with_capacity(local.len());
            for (m, (coordinate, factor)) in local {
                let s = pose.act_motion(&m);
                let rate = Sym::constant(factor) * qd[coordinate];
                let s_v = s.scale(rate);
                vi = vi.add(&s_v);
                s_cols.push((s, coordinate, factor));
            }
            let body_cols = s_cols
                .into_iter()
                .map(|(s, coordinate, factor)| Column {
                    s,
                    s_rate: vi.cross(&s),
                    coordinate,
                    factor,
                })
                .collect();
            v.push(vi);
            cols.push(body_cols);
            // No accelerations: the subtree forces are not used (dead code).
            bodies.set(i, &pose, &inertia, &v[i], &Motion::zero());
        }
        bodies.sum(model);
        let Subtrees {
            inertia: ic,
            rate: ic_rate,
            momentum,
            ..
        } = bodies;
        let mut c = vec![Sym::zero(); nv * nv];
        let mut put = |row: &Column, col: &Column, e: Sym| {
            let x = Sym::constant(row.factor * col.factor) * e;
            let i = row.coordinate * nv + col.coordinate;
            c[i] = c[i] + x;
        };
        let half = Sym::constant(0.5);
        for b in 0..n {
            for k in cols[b].clone() {
                let rho = ic[b].mul_motion(&k.s);
                let rate_s = ic_rate[b].mul_motion(&k.s);
                let s_h = k.s.cross_force(&momentum[b]);
                let b_s = rate_s.add(&s_h).scale(half);
                let bt_s = rate_s.sub(&s_h).scale(half);
                let i_sdot = ic[b].mul_motion(&k.s_rate);
                let f: Force<Sym> = i_sdot.add(&b_s);
                // Rows of this joint's and its ancestors' columns: C_ik = S_i · F_k.
                let mut row = Some(b);
                while let Some(r) = row {
                    for i in cols[r].clone() {
                        let e = i.s.dot(&f);
                        put(&i, &k, e);
                    }
                    row = parents[r];
                }
                // Row k against the columns of strict ancestors i:
                // C_ki = Ṡ_i · I^c S_k + S_i · B^cᵀ S_k.
                let mut up = parents[b];
                while let Some(r) = up {
                    for i in cols[r].clone() {
                        let x = i.s_rate.dot(&rho);
                        let y = i.s.dot(&bt_s);
                        put(&k, &i, x + y);
                    }
                    up = parents[r];
                }
            }
        }
        c.into_iter().map(|x| x.0).collect()
    })
}
