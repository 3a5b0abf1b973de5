//! Analytical derivatives of inverse dynamics, `∂τ/∂q` and `∂τ/∂q̇`, by the
//! recursions of Carpentier & Mansard, "Analytical derivatives of rigid body
//! dynamics algorithms" (RSS 2018), in a frame fixed at the configuration.
//!
//! In such a frame moving joint `j` carries its whole subtree rigidly along
//! the motion `S_j`: a spatial quantity `X` of a body below `j` changes by
//! `S_j × X` (motions), `S_j ×* X` (forces), plus the part that is not rigid,
//! which involves only two motions per joint column,
//!
//! - `dV_j = v_λ × S_j` (the velocity of every body below `j` changes by
//!   `S_j × v + dV_j`),
//! - `dA_j = a_λ × S_j + v_λ × dV_j` (the acceleration by
//!   `S_j × a + dA_j − v × dV_j`),
//!
//! with `λ` the parent of `j`, and gravity entering as the base acceleration
//! `−g`. The non-rigid change of a body's force `f = I a + v ×* I v` is then
//! `I dA_j + B dV_j` with `B δ = İ δ + δ ×* (I v)`, where `İ` is the rate of
//! the body's inertia ([`Inertia::rate`], 9 numbers that sum over a subtree
//! like an inertia). With the subtree sums `I^c`, `İ^c`, momentum `P` and
//! force `F`:
//!
//! - `i` an ancestor of `j` or `j` itself: `∂τ_i/∂q_j = S_i · (I^c_j dA_j +
//!   İ^c_j dV_j + dV_j ×* P_j + S_j ×* F_j)` and `∂τ_i/∂q̇_j = S_i ·
//!   (2 I^c_j dV_j + İ^c_j S_j + S_j ×* P_j)`;
//! - `j` a strict ancestor of `i`: with `ρ_i = I^c_i S_i` and
//!   `β_i = İ^c_i S_i − S_i ×* P_i`, `∂τ_i/∂q_j = ρ_i · dA_j + β_i · dV_j` and
//!   `∂τ_i/∂q̇_j = 2 ρ_i · dV_j + β_i · S_j`;
//! - joints on different branches: zero.
//!
//! `∂τ/∂q̈` is the mass matrix, `M_ij = S_i · ρ_j`, a by-product. The
//! joints' armature adds `a q̈` to `τ` and `diag(a)` to `M`, nothing to the
//! derivatives by `q` and `q̇`.
//!
//! A joint with several columns (the free-flyer: its unit twists, `∂/∂q` in
//! the tangent space of `integrate`) adds two terms. Moving its coordinate
//! `j` also turns its own `S_i` (by `S_j × S_i`), which cancels the rigid
//! part `S_j ×* F_j`: its own rows pair with the non-rigid part only. And its
//! velocity product is `v_λ × S v_j`, where the one-column derivation writes
//! `v × S_j v_j`: the difference `(S v_j) × S_j` enters the `∂/∂q̇` entries
//! as `I^c ((S v_j) × S_j)`. Derived for a root joint (its parent the world
//! at rest).
//!
//! The pairings are the same in any frame fixed at this configuration, so
//! the frame is a free choice ([`Formulation`]), as is the form of a
//! one-column joint's own rows ([`OwnRow`]); they round, and fold on a
//! symbolic scalar, differently.

use nalgebra::Vector3;
use symdyn_model::Model;

use crate::algebra::{Transform, vconst, vzero};
use crate::joint::{JointModel, JointView};
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Motion};
use crate::workspace::Arena;

/// What a one-column joint's own rows pair its `S` with: the non-rigid part
/// of its subtree's force change for `∂τ/∂q` and the change without
/// `S ×* P` for `∂τ/∂q̇`, or the whole changes (`+ S ×* F`, `+ S ×* P`). The
/// two are equal (`S · (S ×* f) = 0`) but fold differently on a symbolic
/// scalar. A multi-column joint's `∂τ/∂q` rows always take the first: its
/// other columns turn with the move.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OwnRow {
    /// The non-rigid parts.
    NonRigid,
    /// The whole changes.
    Whole,
}

/// One of the equivalent forms of the recursions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Formulation {
    /// Each root body's subtree is expressed in the frame of the body `depth`
    /// down its trunk (the chain from the root to the first branching; its
    /// last body if the trunk is shorter): a body in the middle of a chain
    /// keeps every pose short, the root spares the poses the root joint's
    /// rotation.
    pub depth: usize,
    /// A one-column joint's own rows.
    pub own_row: OwnRow,
}

impl Formulation {
    /// The root bodies' own frames, own rows non-rigid: defined on every
    /// tree, and exact like every formulation. The numeric runtime's choice.
    pub const ROOT: Formulation = Formulation {
        depth: 0,
        own_row: OwnRow::NonRigid,
    };
}

/// Where the results go: `nv × nv` matrices row-major and `nv`-vectors,
/// overwritten.
pub struct Outputs<'o, S> {
    /// `∂τ/∂q` (on a floating base in the tangent space of `integrate`).
    pub dtau_dq: &'o mut [S],
    /// `∂τ/∂q̇`.
    pub dtau_dqd: &'o mut [S],
    /// `τ = ID(q, q̇, q̈)`, if wanted.
    pub tau: Option<&'o mut [S]>,
    /// `∂τ/∂q̈ = M(q)`, if wanted.
    pub mass_matrix: Option<&'o mut [S]>,
}

/// A body's inertia: as scalars, and the model's numbers when the scalars
/// are those numbers as constants (then it is moved through the centre of
/// mass, [`Transform::act_body_inertia`]).
#[derive(Clone, Copy, Debug)]
pub struct BodyInertia<'m, S> {
    /// About the body frame's origin.
    pub scalars: Inertia<S>,
    /// The model's inertia, when `scalars` are its constants.
    pub constant: Option<&'m symdyn_model::Inertia>,
}

impl<S: Scalar> BodyInertia<'_, S> {
    /// The model's constant inertia of body `i`.
    pub fn of(model: &Model, i: usize) -> BodyInertia<'_, S> {
        let inertia = &model.joints[i].inertia;
        BodyInertia {
            scalars: Inertia::constant(inertia),
            constant: Some(inertia),
        }
    }

    /// The inertia moved by `pose` (body → anchor frame).
    pub fn moved(&self, pose: &Transform<S>) -> Inertia<S> {
        match self.constant {
            Some(c) => pose.act_body_inertia(c),
            None => pose.act_inertia(&self.scalars),
        }
    }
}

/// The trunk of `root`: the root, then while the body has exactly one
/// child, that child.
fn trunk(model: &Model, root: usize) -> impl Iterator<Item = usize> + '_ {
    core::iter::successors(Some(root), |&b| {
        let mut c = (0..model.bodies()).filter(|&c| model.joints[c].parent == Some(b));
        match (c.next(), c.next()) {
            (Some(only), None) => Some(only),
            _ => None,
        }
    })
}

/// The number of bodies of the longest trunk: the depths of
/// [`Formulation::depth`] that differ are `0..longest_trunk(model)`.
pub fn longest_trunk(model: &Model) -> usize {
    (0..model.bodies())
        .filter(|&r| model.joints[r].parent.is_none())
        .map(|r| trunk(model, r).count())
        .max()
        .unwrap_or(1)
}

/// Each body's frame in the frame of its root subtree's anchor (the body
/// `depth` down the trunk), and at each root body the base acceleration `−g`
/// in that frame (zero elsewhere), from the parent → body transforms `local`.
pub fn frames<S: Scalar, A: Arena>(
    model: &Model,
    local: &[Transform<S>],
    gravity: &Vector3<f64>,
    depth: usize,
) -> (A::Buf<Transform<S>>, A::Buf<Motion<S>>) {
    let n = model.bodies();
    let parent = |i: usize| model.joints[i].parent;
    let mut frame_buf = A::buf(n, Transform::identity());
    let mut base_buf = A::buf(n, Motion::zero());
    let mut set_buf = A::buf(n, false);
    let (frame, base, set) = (frame_buf.as_mut(), base_buf.as_mut(), set_buf.as_mut());
    for root in (0..n).filter(|&i| parent(i).is_none()) {
        let anchor = trunk(model, root).take(depth + 1).last().expect("the root");
        frame[anchor] = Transform::identity();
        set[anchor] = true;
        // Up the trunk: parent = child ∘ (parent → child)⁻¹.
        let mut m = anchor;
        while let Some(p) = parent(m) {
            let inv = local[m].inverse();
            frame[p] = frame[m].compose(&inv);
            set[p] = true;
            m = p;
        }
        // The root's parent is the base: −g in base coordinates, carried
        // into the root body's frame, then into the anchor's.
        let a0 = Motion {
            angular: vzero(),
            linear: vconst(&(-gravity)),
        };
        let in_root = local[m].inv_act_motion(&a0);
        base[m] = frame[m].act_motion(&in_root);
    }
    // Everything else below its parent, parents first.
    for i in 0..n {
        if !set[i] {
            let p = parent(i).expect("roots are anchored");
            frame[i] = frame[p].compose(&local[i]);
        }
    }
    (frame_buf, base_buf)
}

/// Per body, in the anchor frame: the spatial inertia `I`, its rate `İ`, the
/// momentum `I v` and the force `I a + v ×* I v`; after [`Subtrees::sum`],
/// the same of each body's subtree.
pub struct Subtrees<S: Scalar, A: Arena> {
    /// `I` (then `I^c`).
    pub inertia: A::Buf<Inertia<S>>,
    /// `İ` (then `İ^c`).
    pub rate: A::Buf<Inertia<S>>,
    /// `I v` (then `P`).
    pub momentum: A::Buf<Force<S>>,
    /// `I a + v ×* I v` (then `F`).
    pub force: A::Buf<Force<S>>,
}

impl<S: Scalar, A: Arena> Subtrees<S, A> {
    /// Room for `n` bodies.
    pub fn new(n: usize) -> Self {
        let zero = Inertia {
            mass: S::zero(),
            first_moment: vzero(),
            rotational: [vzero(); 3],
        };
        Subtrees {
            inertia: A::buf(n, zero),
            rate: A::buf(n, zero),
            momentum: A::buf(n, Force::zero()),
            force: A::buf(n, Force::zero()),
        }
    }

    /// Body `i`'s terms: `inertia` moved by `pose`, with its velocity `v` and
    /// acceleration `a` in the anchor frame.
    pub fn set(
        &mut self,
        i: usize,
        pose: &Transform<S>,
        inertia: &BodyInertia<'_, S>,
        v: &Motion<S>,
        a: &Motion<S>,
    ) {
        let world = inertia.moved(pose);
        let p = world.mul_motion(v);
        let ia = world.mul_motion(a);
        self.force.as_mut()[i] = v.add_cross_force(&ia, &p);
        self.momentum.as_mut()[i] = p;
        self.rate.as_mut()[i] = world.rate(v);
        self.inertia.as_mut()[i] = world;
    }

    /// Summed over subtrees (children follow their parents in the model).
    pub fn sum(&mut self, model: &Model) {
        let (ic, rate) = (self.inertia.as_mut(), self.rate.as_mut());
        let (momentum, force) = (self.momentum.as_mut(), self.force.as_mut());
        for i in (0..model.bodies()).rev() {
            if let Some(p) = model.joints[i].parent {
                ic[p] = ic[p].add(&ic[i]);
                rate[p] = rate[p].add(&rate[i]);
                momentum[p] = momentum[p].add(&momentum[i]);
                force[p] = force[p].add(&force[i]);
            }
        }
    }
}

/// One velocity column of a body's joint in the anchor frame: `S`, `dV`,
/// `dA`, and the coordinate it drives with the factor (a mimic joint's
/// multiplier).
#[derive(Clone, Copy, Debug)]
struct Column<S> {
    s: Motion<S>,
    dv: Motion<S>,
    da: Motion<S>,
    coordinate: usize,
    factor: f64,
}

/// `(∂τ/∂q, ∂τ/∂q̇)` of `τ = ID(q, q̇, q̈)` under `gravity` (base
/// coordinates) into `out`, optionally with `τ` and `M(q)`, from the parent
/// → body transforms `local` at `q` and each body's inertia, in the form
/// `formulation` (see the [module documentation](self)). On a floating base
/// `∂/∂q` is taken in the tangent space of `integrate`: column `j` is
/// `d/dε τ(integrate(q, ε e_j))`. Zero `q̇`/`q̈` give the derivatives of
/// gravity or of the bias forces. With mimic joints the entries are those of
/// the reduced coordinates.
#[allow(clippy::too_many_arguments)]
pub fn rnea_derivatives<'m, S: Scalar, A: Arena>(
    model: &'m Model,
    local: &[Transform<S>],
    mut inertia: impl FnMut(usize) -> BodyInertia<'m, S>,
    qd: &[S],
    qdd: &[S],
    gravity: &Vector3<f64>,
    formulation: Formulation,
    out: Outputs<'_, S>,
) {
    let (n, nv) = (model.bodies(), model.nv());
    let parent = |i: usize| model.joints[i].parent;
    let (frame, base) = frames::<S, A>(model, local, gravity, formulation.depth);
    let (frame, base) = (frame.as_ref(), base.as_ref());
    let views = |i: usize| JointView::new(&model.joints[i]);
    let columns = (0..n).map(|i| views(i).columns()).sum();
    let z = Motion::zero();
    let zero_column = Column {
        s: z,
        dv: z,
        da: z,
        coordinate: 0,
        factor: 0.0,
    };
    let mut cols_buf = A::buf(columns, zero_column);
    // Body i's columns are cols[span[i].0..span[i].1].
    let mut span_buf = A::buf(n, (0usize, 0usize));
    let mut v_buf = A::buf(n, Motion::zero());
    let mut own_buf = A::buf(n, Motion::zero());
    let mut a_buf = A::buf(n, Motion::zero());
    let mut bodies = Subtrees::<S, A>::new(n);
    let (cols, span) = (cols_buf.as_mut(), span_buf.as_mut());
    let (v, own, a) = (v_buf.as_mut(), own_buf.as_mut(), a_buf.as_mut());
    for i in 0..n {
        let view = views(i);
        let inertia = inertia(i);
        let (v_p, a_p) = match parent(i) {
            Some(p) => (v[p], a[p]),
            None => (Motion::zero(), base[i]),
        };
        let pose = &frame[i];
        let k = view.columns();
        let mut w = Motion::zero();
        let mut acc = a_p;
        let start = if i == 0 { 0 } else { span[i - 1].1 };
        span[i] = (start, start + k);
        for c in 0..k {
            let (coordinate, factor) = view.driver(c);
            let f = S::constant(factor);
            let (rate, rate2) = (f * qd[coordinate], f * qdd[coordinate]);
            let s = pose.act_motion(&view.model.column(c));
            let dv = v_p.cross(&s);
            let a_x_s = a_p.cross(&s);
            let v_x_dv = v_p.cross(&dv);
            let da = a_x_s.add(&v_x_dv);
            let s_rate = s.scale(rate);
            w = w.add(&s_rate);
            // d/dt (S q̇_j) in the anchor frame = S q̈_j + v_λ × S q̇_j.
            let s_rate2 = s.scale(rate2);
            let dv_rate = dv.scale(rate);
            acc = acc.add(&s_rate2);
            acc = acc.add(&dv_rate);
            cols[start + c] = Column {
                s,
                dv,
                da,
                coordinate,
                factor,
            };
        }
        v[i] = v_p.add(&w);
        own[i] = w;
        a[i] = acc;
        bodies.set(i, pose, &inertia, &v[i], &a[i]);
    }
    bodies.sum(model);
    let (ic, ic_rate) = (bodies.inertia.as_ref(), bodies.rate.as_ref());
    let (momentum, force) = (bodies.momentum.as_ref(), bodies.force.as_ref());
    let Outputs {
        dtau_dq: dq,
        dtau_dqd: dqd,
        mut tau,
        mut mass_matrix,
    } = out;
    dq.fill(S::zero());
    dqd.fill(S::zero());
    for x in tau.iter_mut().chain(mass_matrix.iter_mut()) {
        x.fill(S::zero());
    }
    let mut put = |row: &Column<S>, col: &Column<S>, eq: S, eqd: S| {
        let k = S::constant(row.factor * col.factor);
        let (x, y) = (k * eq, k * eqd);
        let i = row.coordinate * nv + col.coordinate;
        dq[i] = dq[i] + x;
        dqd[i] = dqd[i] + y;
    };
    // Adds the entry `S_i · ρ_j` of M, and its mirror off the joint's own block.
    let add_mass = |m: &mut [S], i: &Column<S>, j: &Column<S>, e: S, mirror: bool| {
        let ke = S::constant(i.factor * j.factor) * e;
        let (r, c) = (i.coordinate, j.coordinate);
        m[r * nv + c] = m[r * nv + c] + ke;
        if mirror {
            m[c * nv + r] = m[c * nv + r] + ke;
        }
    };
    for b in 0..n {
        let body_cols = &cols[span[b].0..span[b].1];
        let multi = body_cols.len() > 1;
        for j in body_cols {
            if let Some(tau) = tau.as_deref_mut() {
                let t = S::constant(j.factor) * j.s.dot(&force[b]);
                tau[j.coordinate] = tau[j.coordinate] + t;
            }
            let rho = ic[b].mul_motion(&j.s);
            let s_p = j.s.cross_force(&momentum[b]);
            let rate_s = ic_rate[b].mul_motion(&j.s);
            let beta = rate_s.sub(&s_p);
            let non_rigid = {
                let t1 = ic[b].mul_motion(&j.da);
                let t2 = ic_rate[b].mul_motion(&j.dv);
                let t = t1.add(&t2);
                j.dv.add_cross_force(&t, &momentum[b])
            };
            let df_dq = j.s.add_cross_force(&non_rigid, &force[b]);
            // And of q̇_j; without the `S ×* P` term (`own_dqd`) for the
            // joint's own row, where it pairs to zero.
            let (df_dqd, own_dqd) = {
                let two_dv = j.dv.scale(S::constant(2.0));
                let t = ic[b].mul_motion(&two_dv);
                let without_sp = t.add(&rate_s);
                let mut t = without_sp.add(&s_p);
                if multi {
                    // The joint's velocity product is v_λ × S v_j.
                    let wxs = own[b].cross(&j.s);
                    let c = ic[b].mul_motion(&wxs);
                    t = t.add(&c);
                }
                (t, without_sp)
            };
            // Rows of j's own joint and of its ancestors' joints.
            let mut row = Some(b);
            while let Some(r) = row {
                let (f, fd) = match (r == b, multi, formulation.own_row) {
                    (true, true, _) => (non_rigid, df_dqd),
                    (true, false, OwnRow::NonRigid) => (non_rigid, own_dqd),
                    _ => (df_dq, df_dqd),
                };
                for i in &cols[span[r].0..span[r].1] {
                    let (eq, eqd) = (i.s.dot(&f), i.s.dot(&fd));
                    put(i, j, eq, eqd);
                    if let Some(m) = mass_matrix.as_deref_mut() {
                        add_mass(m, i, j, i.s.dot(&rho), r != b);
                    }
                }
                row = parent(r);
            }
            // Row j, columns of the strict ancestors' joints.
            let mut up = parent(b);
            while let Some(r) = up {
                let ancestor = &cols[span[r].0..span[r].1];
                for c in ancestor {
                    let x = c.dv.dot(&beta);
                    let y = c.da.dot(&rho);
                    let eq = x + y;
                    let x = S::constant(2.0) * c.dv.dot(&rho);
                    let y = c.s.dot(&beta);
                    let mut eqd = x + y;
                    if ancestor.len() > 1 {
                        let z = own[r].cross(&c.s).dot(&rho);
                        eqd = eqd + z;
                    }
                    put(j, c, eq, eqd);
                }
                up = parent(r);
            }
        }
    }
    // The armature: `τ += a q̈` and `M += diag(a)`; it depends on neither q nor q̇.
    if let Some(tau) = tau {
        crate::rnea::add_armature_times(model, qdd, tau);
    }
    if let Some(m) = mass_matrix {
        crate::crba::add_armature(model, |k, a| {
            m[k * nv + k] = m[k * nv + k] + S::constant(a);
        });
    }
}
