//! Symbolic analytical derivatives of inverse dynamics, `∂τ/∂q` and `∂τ/∂q̇`:
//! the recursions of Carpentier & Mansard (RSS 2018) in the base frame, the
//! same as the runtime's `rnea_derivatives` (whose module documentation
//! derives them), over the expression graph.
//!
//! In base coordinates a change of `q_j` moves the subtree of `j` rigidly, so
//! each entry of the derivative matrices is one or two pairings of a
//! per-joint motion (`S_j`, `dV_j`, `dA_j`) with a per-subtree force; nothing
//! is carried from frame to frame per entry, as forward-mode differentiation
//! of the body-frame RNE must. The per-body work is larger (base-frame
//! inertias and their rates), so which formulation is cheaper depends on the
//! robot: [`crate::functions`] emits the one with fewer operations.
//!
//! Every joint contributes one motion per velocity column, so a floating
//! base runs the same recursions with the free-flyer as a six-column root
//! joint, `∂/∂q` in the tangent space of `integrate` (nv × nv).

use nalgebra::Vector3;

use crate::expr::{Graph, Id};
use crate::kinematics::SymModel;
use crate::spatial::{SymForce, SymInertia, SymMotion};
use crate::sym::{SymOps, SymTransform, symmetric};

/// `(∂τ/∂q, ∂τ/∂q̇)` of `τ = ID(q, q̇, q̈)` under `gravity`, each nv × nv
/// row-major (on a fixed base `q` and `q̇` have the same size; on a floating
/// base `∂/∂q` is taken in the tangent space of `integrate`, column `j`
/// `d/dε τ(integrate(q, ε e_j))`). `qd`, `qdd` are velocity-sized ids
/// (zeros give the derivatives of gravity, or of the bias forces).
///
/// The pairings are the same in any frame fixed at this configuration. Each
/// root body's subtree is expressed in the frame of one body of its trunk
/// (the chain from the root down to the first branching): a body in the
/// middle of a chain keeps every pose short, the root spares the poses the
/// root joint's rotation. Every depth along the trunks is built, with each
/// form of the diagonal ([`OwnRow`]), and the one with the fewest
/// operations kept.
pub fn rnea_derivatives(
    sm: &mut SymModel,
    qd: &[Id],
    qdd: &[Id],
    gravity: &Vector3<f64>,
) -> (Vec<Id>, Vec<Id>) {
    let deepest = trunks(sm).iter().map(Vec::len).max().unwrap_or(1);
    let mut best: Option<(usize, Derivatives)> = None;
    for depth in 0..deepest.min(MAX_FRAME_DEPTH) {
        for own_row in [OwnRow::NonRigid, OwnRow::Whole] {
            let out = in_trunk_frames(sm, qd, qdd, gravity, depth, own_row);
            let mut all = out.0.clone();
            all.extend(&out.1);
            let ops = sm.g.op_count(&all).total();
            if best.as_ref().is_none_or(|(b, _)| ops < *b) {
                best = Some((ops, out));
            }
        }
    }
    best.expect("at least depth 0").1
}

/// What a one-column joint's own rows pair its `S` with: the non-rigid part
/// of its subtree's force change for `∂τ/∂q` and the change without
/// `S ×* h` for `∂τ/∂q̇`, or the whole changes (`+ S ×* f`, `+ S ×* h`). The
/// two are equal (`S · (S ×* f) = 0`) but fold differently: the first is
/// cheaper for the Panda's ∂ID (87 operations), the second for its ∂g (11)
/// and the floating quadruped's ∂ID. A multi-column joint's `∂τ/∂q` row
/// always takes the first: its other columns turn with the move.
#[derive(Clone, Copy, PartialEq, Eq)]
enum OwnRow {
    NonRigid,
    Whole,
}

/// `(∂τ/∂q, ∂τ/∂q̇)`, row-major.
type Derivatives = (Vec<Id>, Vec<Id>);

/// Trunk depths tried by [`rnea_derivatives`], bounded because each try
/// builds the whole derivative graph. On the UR5e and the Panda depth 0 or 1
/// wins and every depth beyond 3 costs more than depth 0 (up to 1.8×).
pub(crate) const MAX_FRAME_DEPTH: usize = 4;

/// For each root body, its trunk: the root, then while the body has exactly
/// one child, that child.
pub(crate) fn trunks(sm: &SymModel) -> Vec<Vec<usize>> {
    let n = sm.model.bodies();
    let parents: Vec<Option<usize>> = (0..n).map(|i| sm.model.joints[i].parent).collect();
    (0..n)
        .filter(|&i| parents[i].is_none())
        .map(|root| {
            let mut trunk = vec![root];
            loop {
                let last = *trunk.last().expect("non-empty");
                let mut c = (0..n).filter(|&c| parents[c] == Some(last));
                match (c.next(), c.next()) {
                    (Some(only), None) => trunk.push(only),
                    _ => break trunk,
                }
            }
        })
        .collect()
}

/// Each body's frame in the frame of its root subtree's anchor (the body
/// `depth` down the trunk), and, for each root body, the base acceleration
/// `−g` in that frame.
pub(crate) fn frames(
    sm: &mut SymModel,
    gravity: &Vector3<f64>,
    depth: usize,
) -> (Vec<SymTransform>, Vec<Option<SymMotion>>) {
    let n = sm.model.bodies();
    let parents: Vec<Option<usize>> = (0..n).map(|i| sm.model.joints[i].parent).collect();
    let mut frame: Vec<Option<SymTransform>> = vec![None; n];
    let mut base = vec![None; n];
    let trunks = trunks(sm);
    let g = &mut sm.g;
    let (zero, one) = (g.zero(), g.one());
    let identity = SymTransform {
        r: [[one, zero, zero], [zero, one, zero], [zero, zero, one]],
        p: [zero; 3],
    };
    for trunk in trunks {
        let anchor = trunk[depth.min(trunk.len() - 1)];
        frame[anchor] = Some(identity);
        // Up the trunk: parent = child ∘ (parent → child)⁻¹.
        let mut m = anchor;
        while let Some(p) = parents[m] {
            let x = frame[m].expect("set on the way up");
            let inv = inverse(g, &sm.local[m]);
            frame[p] = Some(g.compose(&x, &inv));
            m = p;
        }
        // The root's parent is the base: −g in base coordinates, carried
        // into the root body's frame, then into the anchor's.
        let a0 = SymMotion {
            angular: g.v3zero(),
            linear: g.v3c(&(-gravity)),
        };
        let in_root = sm.local[m].inv_act_motion(g, &a0);
        let root_frame = frame[m].expect("set");
        base[m] = Some(act_motion(g, &root_frame, &in_root));
    }
    // Everything else below its parent, parents first.
    for i in 0..n {
        if frame[i].is_none() {
            let p = parents[i].expect("roots are anchored");
            let x = frame[p].expect("parents first");
            frame[i] = Some(g.compose(&x, &sm.local[i]));
        }
    }
    (
        frame.into_iter().map(|f| f.expect("every body")).collect(),
        base,
    )
}

/// Per body, in the anchor frame: the spatial inertia `I`, its rate `İ`, the
/// momentum `I v` and the force `I a + v ×* I v`; after [`Subtrees::summed`],
/// the same of each body's subtree.
pub(crate) struct Subtrees {
    pub(crate) ic: Vec<SymInertia>,
    pub(crate) ic_rate: Vec<SymInertia>,
    pub(crate) momentum: Vec<SymForce>,
    pub(crate) force: Vec<SymForce>,
}

impl Subtrees {
    pub(crate) fn with_capacity(n: usize) -> Self {
        Subtrees {
            ic: Vec::with_capacity(n),
            ic_rate: Vec::with_capacity(n),
            momentum: Vec::with_capacity(n),
            force: Vec::with_capacity(n),
        }
    }

    /// The next body's terms: `inertia` (body frame) moved by `pose`, with
    /// its velocity `v` and acceleration `a` in the anchor frame.
    pub(crate) fn push(
        &mut self,
        g: &mut Graph,
        pose: &SymTransform,
        inertia: &SymInertia,
        v: &SymMotion,
        a: &SymMotion,
    ) {
        let world = act_body_inertia(g, pose, inertia);
        let p = world.mul_motion(g, v);
        let ia = world.mul_motion(g, a);
        self.force.push(v.add_cross_force(g, &ia, &p));
        self.momentum.push(p);
        self.ic_rate.push(inertia_rate(g, &world, v));
        self.ic.push(world);
    }

    /// Summed over subtrees (bodies in model order: children follow their parents).
    pub(crate) fn summed(mut self, g: &mut Graph, parents: &[Option<usize>]) -> Self {
        for i in (0..parents.len()).rev() {
            if let Some(p) = parents[i] {
                self.ic[p] = self.ic[p].add(g, &self.ic[i]);
                self.ic_rate[p] = self.ic_rate[p].add(g, &self.ic_rate[i]);
                self.momentum[p] = self.momentum[p].add(g, &self.momentum[i]);
                self.force[p] = self.force[p].add(g, &self.force[i]);
            }
        }
        self
    }
}

/// A body's inertia (about its frame's origin) moved by `pose`. A constant
/// inertia goes through its centre of mass, `c' = R c + p`,
/// `I' = R I_c Rᵀ + m (|c'|² 1 − c' c'ᵀ)`: about 40 operations fewer than
/// [`SymTransform::act_inertia`], whose form also serves inertias given as
/// inputs (where `c = h / m` would divide).
fn act_body_inertia(g: &mut Graph, pose: &SymTransform, inertia: &SymInertia) -> SymInertia {
    let constant = |g: &Graph, ids: &[Id]| {
        ids.iter()
            .map(|&x| g.value(x))
            .collect::<Option<Vec<f64>>>()
    };
    let (Some(m), Some(h), Some(io)) = (
        g.value(inertia.mass),
        constant(g, &inertia.first_moment),
        constant(g, &inertia.rotational.concat()),
    ) else {
        return pose.act_inertia(g, inertia);
    };
    if m <= 0.0 {
        return pose.act_inertia(g, inertia);
    }
    let c = nalgebra::Vector3::new(h[0], h[1], h[2]) / m;
    let about_com = nalgebra::Matrix3::from_row_slice(&io)
        - (nalgebra::Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
    let (r, p) = (&pose.r, &pose.p);
    let rc = {
        let c = g.v3c(&c);
        g.mv(r, &c)
    };
    let c_new = g.vadd(&rc, p);
    let ri = {
        let i = g.m3c(&about_com);
        g.mm(r, &i)
    };
    let mass = g.constant(m);
    let first_moment = g.vscale(mass, &c_new);
    let hc = g.dot(&first_moment, &c_new);
    let rotational = symmetric(g, |g, i, j| {
        let rir = g.dot(&ri[i], &r[j]);
        let hicj = g.mul(first_moment[i], c_new[j]);
        let e = g.sub(rir, hicj);
        if i == j { g.add(e, hc) } else { e }
    });
    SymInertia {
        mass,
        first_moment,
        rotational,
    }
}

/// `x⁻¹ = (Rᵀ, −Rᵀ p)`.
fn inverse(g: &mut Graph, x: &SymTransform) -> SymTransform {
    let r: [[Id; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| x.r[j][i]));
    let rp = g.mv(&r, &x.p);
    let zero = g.v3zero();
    SymTransform {
        r,
        p: g.vsub(&zero, &rp),
    }
}

/// A motion in the coordinates of the frame `x` maps from: `(R ω, R v + p × R ω)`.
pub(crate) fn act_motion(g: &mut Graph, x: &SymTransform, m: &SymMotion) -> SymMotion {
    let angular = g.mv(&x.r, &m.angular);
    let rv = g.mv(&x.r, &m.linear);
    let pxw = g.cross(&x.p, &angular);
    SymMotion {
        angular,
        linear: g.vadd(&rv, &pxw),
    }
}

/// Motion cross product `a × b = (ω_a × ω_b, ω_a × v_b + v_a × ω_b)`.
pub(crate) fn cross(g: &mut Graph, a: &SymMotion, b: &SymMotion) -> SymMotion {
    let angular = g.cross(&a.angular, &b.angular);
    let wv = g.cross(&a.angular, &b.linear);
    let vw = g.cross(&a.linear, &b.angular);
    SymMotion {
        angular,
        linear: g.vadd(&wv, &vw),
    }
}

/// Force cross product `m ×* f = (ω × n + v × f, ω × f)`.
pub(crate) fn cross_force(g: &mut Graph, m: &SymMotion, f: &SymForce) -> SymForce {
    let zero = SymForce::zero(g);
    m.add_cross_force(g, &zero, f)
}

/// The rate of change `İ = v ×* I − I v×` of a base-frame inertia moving with
/// `v = (ω, u)`: a massless inertia with first moment `ω × h + m u` and
/// rotational part `ω× I_o − I_o ω× − (h uᵀ + u hᵀ) + 2 (u·h) 1`.
fn inertia_rate(g: &mut Graph, c: &SymInertia, v: &SymMotion) -> SymInertia {
    let (w, u, h) = (&v.angular, &v.linear, &c.first_moment);
    let wxh = g.cross(w, h);
    let mu = g.vscale(c.mass, u);
    let first_moment = g.vadd(&wxh, &mu);
    // ω× I_o, row i: ω × (column j of I_o) gives column j of the product.
    let cols: [[Id; 3]; 3] = std::array::from_fn(|j| {
        let col = [c.rotational[0][j], c.rotational[1][j], c.rotational[2][j]];
        g.cross(w, &col)
    });
    let uh = g.dot(u, h);
    let two = g.constant(2.0);
    let two_uh = g.mul(two, uh);
    let rotational = symmetric(g, |g, i, j| {
        // (ω× I_o)_ij + (ω× I_o)_ji − h_i u_j − u_i h_j.
        let sym = g.add(cols[j][i], cols[i][j]);
        let a = g.mul(h[i], u[j]);
        let b = g.mul(u[i], h[j]);
        let hu = g.add(a, b);
        let e = g.sub(sym, hu);
        if i == j { g.add(e, two_uh) } else { e }
    });
    let zero = g.zero();
    SymInertia {
        mass: zero,
        first_moment,
        rotational,
    }
}

/// One velocity column of a body's joint: its motion in the anchor frame,
/// and the coordinate it drives with the factor (a mimic joint's multiplier).
#[derive(Clone, Copy)]
struct Column {
    s: SymMotion,
    dv: SymMotion,
    da: SymMotion,
    coordinate: usize,
    factor: f64,
}

/// [`rnea_derivatives`] with each root subtree in the frame of the body
/// `depth` down its trunk (the trunk's last body if it is shorter), one
/// motion per velocity column of each joint: the free-flyer's six unit
/// twists (with the two terms a multi-column joint adds, derived in the
/// runtime's `floating_rnea_derivatives`), or the one motion subspace.
fn in_trunk_frames(
    sm: &mut SymModel,
    qd: &[Id],
    qdd: &[Id],
    gravity: &Vector3<f64>,
    depth: usize,
    own_row: OwnRow,
) -> (Vec<Id>, Vec<Id>) {
    let n = sm.model.bodies();
    let parents: Vec<Option<usize>> = (0..n).map(|i| sm.model.joints[i].parent).collect();
    let (frame, base_acceleration) = frames(sm, gravity, depth);
    let mut cols: Vec<Vec<Column>> = Vec::with_capacity(n);
    let mut v: Vec<SymMotion> = Vec::with_capacity(n);
    let mut own: Vec<SymMotion> = Vec::with_capacity(n);
    let mut a: Vec<SymMotion> = Vec::with_capacity(n);
    let mut bodies = Subtrees::with_capacity(n);
    for i in 0..n {
        let joint = sm.joint(i);
        let inertia = sm.inertia(i);
        let g = &mut sm.g;
        let (v_p, a_p) = match parents[i] {
            Some(p) => (v[p], a[p]),
            None => (
                SymMotion::zero(g),
                base_acceleration[i].expect("roots have one"),
            ),
        };
        let pose = frame[i];
        // (local motion, rate of q̇, rate of q̈, coordinate, factor) per column.
        let local: Vec<(SymMotion, Id, Id, usize, f64)> = joint
            .columns(g)
            .into_iter()
            .map(|(m, k, f)| {
                let factor = g.constant(f);
                (m, g.mul(factor, qd[k]), g.mul(factor, qdd[k]), k, f)
            })
            .collect();
        let mut w = SymMotion::zero(g);
        let mut acc = a_p;
        let mut body_cols = Vec::with_capacity(local.len());
        for (m, rate, rate2, coordinate, factor) in local {
            let s = act_motion(g, &pose, &m);
            let dv = cross(g, &v_p, &s);
            let a_x_s = cross(g, &a_p, &s);
            let v_x_dv = cross(g, &v_p, &dv);
            let da = a_x_s.add(g, &v_x_dv);
            let s_rate = s.scale(g, rate);
            w = w.add(g, &s_rate);
            let s_rate2 = s.scale(g, rate2);
            let dv_rate = dv.scale(g, rate);
            acc = acc.add(g, &s_rate2);
            acc = acc.add(g, &dv_rate);
            body_cols.push(Column {
                s,
                dv,
                da,
                coordinate,
                factor,
            });
        }
        v.push(v_p.add(g, &w));
        own.push(w);
        a.push(acc);
        cols.push(body_cols);
        bodies.push(g, &pose, &inertia, &v[i], &a[i]);
    }
    let Subtrees {
        ic,
        ic_rate,
        momentum,
        force,
    } = bodies.summed(&mut sm.g, &parents);
    let nv = sm.model.nv();
    let g = &mut sm.g;
    let zero = g.zero();
    let mut dq = vec![zero; nv * nv];
    let mut dqd = vec![zero; nv * nv];
    let mut put = |g: &mut Graph, row: &Column, col: &Column, eq: Id, eqd: Id| {
        let k = g.constant(row.factor * col.factor);
        let (x, y) = (g.mul(k, eq), g.mul(k, eqd));
        let i = row.coordinate * nv + col.coordinate;
        dq[i] = g.add(dq[i], x);
        dqd[i] = g.add(dqd[i], y);
    };
    for b in 0..n {
        let multi = cols[b].len() > 1;
        for j in cols[b].clone() {
            let rho = ic[b].mul_motion(g, &j.s);
            let s_p = cross_force(g, &j.s, &momentum[b]);
            let rate_s = ic_rate[b].mul_motion(g, &j.s);
            let beta = rate_s.sub(g, &s_p);
            let non_rigid = {
                let t1 = ic[b].mul_motion(g, &j.da);
                let t2 = ic_rate[b].mul_motion(g, &j.dv);
                let t = t1.add(g, &t2);
                j.dv.add_cross_force(g, &t, &momentum[b])
            };
            let df_dq = j.s.add_cross_force(g, &non_rigid, &force[b]);
            // And of q̇_j; without the `S ×* h` term (`own_dqd`) for the joint's
            // own row, where it pairs to zero.
            let (df_dqd, own_dqd) = {
                let two_dv = {
                    let two = g.constant(2.0);
                    j.dv.scale(g, two)
                };
                let t = ic[b].mul_motion(g, &two_dv);
                let without_sp = t.add(g, &rate_s);
                let mut t = without_sp.add(g, &s_p);
                if multi {
                    // The joint's velocity product is v_λ × S v_j (see the runtime).
                    let wxs = cross(g, &own[b], &j.s);
                    let c = ic[b].mul_motion(g, &wxs);
                    t = t.add(g, &c);
                }
                (t, without_sp)
            };
            let mut row = Some(b);
            while let Some(r) = row {
                // Within j's own joint, S_i turns with the move: only the
                // non-rigid part of the force's change remains. A one-column
                // joint may pair either form ([`OwnRow`]).
                let (f, fd) = match (r == b, multi, own_row) {
                    (true, true, _) => (non_rigid, df_dqd),
                    (true, false, OwnRow::NonRigid) => (non_rigid, own_dqd),
                    _ => (df_dq, df_dqd),
                };
                for i in cols[r].clone() {
                    let (eq, eqd) = (i.s.dot(g, &f), i.s.dot(g, &fd));
                    put(g, &i, &j, eq, eqd);
                }
                row = parents[r];
            }
            let mut up = parents[b];
            while let Some(r) = up {
                for c in cols[r].clone() {
                    let x = c.dv.dot(g, &beta);
                    let y = c.da.dot(g, &rho);
                    let eq = g.add(x, y);
                    let two = g.constant(2.0);
                    let x = c.dv.dot(g, &rho);
                    let x = g.mul(two, x);
                    let y = c.s.dot(g, &beta);
                    let mut eqd = g.add(x, y);
                    if cols[r].len() > 1 {
                        let wxs = cross(g, &own[r], &c.s);
                        let z = wxs.dot(g, &rho);
                        eqd = g.add(eqd, z);
                    }
                    put(g, &j, &c, eq, eqd);
                }
                up = parents[r];
            }
        }
    }
    (dq, dqd)
}
