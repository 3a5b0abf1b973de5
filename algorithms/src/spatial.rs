//! Spatial (6-D) algebra over a [`Scalar`], in Featherstone's notation and
//! Pinocchio's names: angular part first; `act_*` carries a quantity from
//! child to parent coordinates, `inv_act_*` from parent to child.
//!
//! Every operation evaluates in a fixed order (angular before linear,
//! products before sums), which a symbolic scalar turns into the order of the
//! emitted statements.

use crate::algebra::{
    Mat3, Transform, Vec3, cross, dot, mm, mtv, mv, symmetric, vadd, vscale, vsub, vzero,
};
use crate::scalar::Scalar;

/// A spatial motion vector `(ω, v)`: angular velocity and the linear velocity
/// of the point at the frame origin (or their rates).
#[derive(Clone, Copy, Debug)]
pub struct Motion<S> {
    /// Angular velocity (or acceleration).
    pub angular: Vec3<S>,
    /// Linear velocity of the point at the frame origin (or its acceleration).
    pub linear: Vec3<S>,
}

/// A spatial force vector `(n, f)`: moment about the frame origin, force.
#[derive(Clone, Copy, Debug)]
pub struct Force<S> {
    /// Moment about the frame origin.
    pub angular: Vec3<S>,
    /// Force.
    pub linear: Vec3<S>,
}

/// A spatial inertia about a frame's origin: mass `m`, first moment
/// `h = m c`, rotational inertia `I_o` about the origin.
#[derive(Clone, Copy, Debug)]
pub struct Inertia<S> {
    /// Mass.
    pub mass: S,
    /// First moment of mass `m c`.
    pub first_moment: Vec3<S>,
    /// Rotational inertia about the frame origin.
    pub rotational: Mat3<S>,
}

impl<S: Scalar> Motion<S> {
    /// The zero motion.
    pub fn zero() -> Self {
        Self {
            angular: vzero(),
            linear: vzero(),
        }
    }

    /// `self + m`.
    pub fn add(&self, m: &Motion<S>) -> Motion<S> {
        Motion {
            angular: vadd(&self.angular, &m.angular),
            linear: vadd(&self.linear, &m.linear),
        }
    }

    /// `self · k` for a scalar `k` (e.g. `S q̇`).
    pub fn scale(&self, k: S) -> Motion<S> {
        Motion {
            angular: vscale(k, &self.angular),
            linear: vscale(k, &self.linear),
        }
    }

    /// The power pairing `self · f = ω·n + v·f` (e.g. `Sᵀ f`).
    pub fn dot(&self, f: &Force<S>) -> S {
        let a = dot(&self.angular, &f.angular);
        let b = dot(&self.linear, &f.linear);
        a + b
    }

    /// `self × m = (ω × ω_m, ω × v_m + v × ω_m)`, the motion cross product.
    pub fn cross(&self, m: &Motion<S>) -> Motion<S> {
        let angular = cross(&self.angular, &m.angular);
        let wv = cross(&self.angular, &m.linear);
        let vw = cross(&self.linear, &m.angular);
        Motion {
            angular,
            linear: vadd(&wv, &vw),
        }
    }

    /// `base + self ×* f = (n_b + ω×n + v×f, f_b + ω×f)`: a force plus the
    /// rate of change of `f` in a frame moving with `self` (the bias force
    /// `I a + v ×* I v` of Newton-Euler), accumulated term by term.
    pub fn add_cross_force(&self, base: &Force<S>, f: &Force<S>) -> Force<S> {
        let wn = cross(&self.angular, &f.angular);
        let vf = cross(&self.linear, &f.linear);
        let wf = cross(&self.angular, &f.linear);
        let t = vadd(&base.angular, &wn);
        Force {
            angular: vadd(&t, &vf),
            linear: vadd(&base.linear, &wf),
        }
    }
}

impl<S: Scalar> Force<S> {
    /// The zero force.
    pub fn zero() -> Self {
        Self {
            angular: vzero(),
            linear: vzero(),
        }
    }

    /// `self + f`.
    pub fn add(&self, f: &Force<S>) -> Force<S> {
        Force {
            angular: vadd(&self.angular, &f.angular),
            linear: vadd(&self.linear, &f.linear),
        }
    }

    /// `self − f`.
    pub fn sub(&self, f: &Force<S>) -> Force<S> {
        Force {
            angular: vsub(&self.angular, &f.angular),
            linear: vsub(&self.linear, &f.linear),
        }
    }
}

impl<S: Scalar> Inertia<S> {
    /// The model's constant inertia of a body, about its frame origin.
    pub fn constant(inertia: &symdyn_model::Inertia) -> Self {
        Self {
            mass: S::constant(inertia.mass),
            first_moment: crate::algebra::vconst(&(inertia.com * inertia.mass)),
            rotational: crate::algebra::mconst(&inertia.inertia_about_origin()),
        }
    }

    /// The inertia of the ten parameters `[m, m·cx, m·cy, m·cz, Ixx, Ixy,
    /// Iyy, Ixz, Iyz, Izz]` (about the frame origin).
    pub fn from_parameters(p: &[S; 10]) -> Self {
        Self {
            mass: p[0],
            first_moment: [p[1], p[2], p[3]],
            rotational: [[p[4], p[5], p[7]], [p[5], p[6], p[8]], [p[7], p[8], p[9]]],
        }
    }

    /// `I v = (I_o ω + h × v, m v − h × ω)`: momentum for a velocity, or the
    /// inertial force for an acceleration.
    pub fn mul_motion(&self, m: &Motion<S>) -> Force<S> {
        let iw = mv(&self.rotational, &m.angular);
        let hv = cross(&self.first_moment, &m.linear);
        let angular = vadd(&iw, &hv);
        let mlin = vscale(self.mass, &m.linear);
        let hw = cross(&self.first_moment, &m.angular);
        Force {
            angular,
            linear: vsub(&mlin, &hw),
        }
    }

    /// `self + other` (two bodies rigidly joined, both about the same frame).
    pub fn add(&self, other: &Inertia<S>) -> Inertia<S> {
        Inertia {
            mass: self.mass + other.mass,
            first_moment: vadd(&self.first_moment, &other.first_moment),
            rotational: core::array::from_fn(|i| {
                core::array::from_fn(|j| self.rotational[i][j] + other.rotational[i][j])
            }),
        }
    }
}

/// Changes of frame; `self = (R, p)` maps child coordinates to parent coordinates.
impl<S: Scalar> Transform<S> {
    /// A motion given in parent coordinates, in child coordinates:
    /// `(Rᵀ ω, Rᵀ (v + ω × p))`.
    pub fn inv_act_motion(&self, m: &Motion<S>) -> Motion<S> {
        let angular = mtv(&self.r, &m.angular);
        let wxp = cross(&m.angular, &self.p);
        let vsum = vadd(&m.linear, &wxp);
        Motion {
            angular,
            linear: mtv(&self.r, &vsum),
        }
    }

    /// A motion given in child coordinates, in parent coordinates:
    /// `(R ω, R v + p × R ω)`.
    pub fn act_motion(&self, m: &Motion<S>) -> Motion<S> {
        let angular = mv(&self.r, &m.angular);
        let rv = mv(&self.r, &m.linear);
        let pxw = cross(&self.p, &angular);
        Motion {
            angular,
            linear: vadd(&rv, &pxw),
        }
    }

    /// A force given in child coordinates, in parent coordinates:
    /// `(R n + p × R f, R f)`.
    pub fn act_force(&self, f: &Force<S>) -> Force<S> {
        let rf = mv(&self.r, &f.linear);
        let rn = mv(&self.r, &f.angular);
        let pxf = cross(&self.p, &rf);
        Force {
            angular: vadd(&rn, &pxf),
            linear: rf,
        }
    }

    /// An inertia given about the child frame, about the parent frame:
    /// `h' = R h + m p`,
    /// `I' = R I Rᵀ + 2 (p·Rh) 1 − p (Rh)ᵀ − (Rh) pᵀ + m (|p|² 1 − p pᵀ)`.
    pub fn act_inertia(&self, c: &Inertia<S>) -> Inertia<S> {
        let (r, p) = (&self.r, &self.p);
        let rh = mv(r, &c.first_moment);
        let mp = vscale(c.mass, p);
        let h = vadd(&rh, &mp);
        let ri = mm(r, &c.rotational);
        let prh = dot(p, &rh);
        let two_prh = S::constant(2.0) * prh;
        let pp = dot(p, p);
        let mpp = c.mass * pp;
        let diag = two_prh + mpp;
        let io = symmetric(|i, j| {
            let rir = dot(&ri[i], &r[j]);
            let a = p[i] * rh[j];
            let b = rh[i] * p[j];
            let pij = p[i] * p[j];
            let mpij = c.mass * pij;
            let cross = a + b;
            let t = cross + mpij;
            let e = rir - t;
            if i == j { e + diag } else { e }
        });
        Inertia {
            mass: c.mass,
            first_moment: h,
            rotational: io,
        }
    }
}

impl From<Motion<f64>> for symdyn_model::Motion {
    fn from(m: Motion<f64>) -> Self {
        symdyn_model::Motion::new(m.angular.into(), m.linear.into())
    }
}

impl From<Force<f64>> for symdyn_model::Force {
    fn from(f: Force<f64>) -> Self {
        symdyn_model::Force::new(f.angular.into(), f.linear.into())
    }
}

impl<S: Scalar> Motion<S> {
    /// `self ×* f = (ω × n + v × f, ω × f)`, the force cross product.
    pub fn cross_force(&self, f: &Force<S>) -> Force<S> {
        let wn = cross(&self.angular, &f.angular);
        let vf = cross(&self.linear, &f.linear);
        let wf = cross(&self.angular, &f.linear);
        Force {
            angular: vadd(&wn, &vf),
            linear: wf,
        }
    }
}

impl<S: Scalar> Force<S> {
    /// `self · k` for a scalar `k`.
    pub fn scale(&self, k: S) -> Force<S> {
        Force {
            angular: vscale(k, &self.angular),
            linear: vscale(k, &self.linear),
        }
    }
}

impl<S: Scalar> Inertia<S> {
    /// The rate of change `İ = v ×* I − I v×` of an inertia moving with
    /// `v = (ω, u)`, in a frame fixed at this instant: a massless inertia
    /// with first moment `ω × h + m u` and rotational part
    /// `ω× I_o − I_o ω× − (h uᵀ + u hᵀ) + 2 (u·h) 1`. It sums over bodies like
    /// an inertia: 9 numbers instead of a 6×6 matrix.
    pub fn rate(&self, v: &Motion<S>) -> Inertia<S> {
        let (w, u, h) = (&v.angular, &v.linear, &self.first_moment);
        let wxh = cross(w, h);
        let mu = vscale(self.mass, u);
        let first_moment = vadd(&wxh, &mu);
        // ω × (column j of I_o) is column j of ω× I_o.
        let cols: [Vec3<S>; 3] = core::array::from_fn(|j| {
            let r = &self.rotational;
            cross(w, &[r[0][j], r[1][j], r[2][j]])
        });
        let uh = dot(u, h);
        let two_uh = S::constant(2.0) * uh;
        let rotational = symmetric(|i, j| {
            // (ω× I_o)_ij + (ω× I_o)_ji − h_i u_j − u_i h_j.
            let sym = cols[j][i] + cols[i][j];
            let a = h[i] * u[j];
            let b = u[i] * h[j];
            let hu = a + b;
            let e = sym - hu;
            if i == j { e + two_uh } else { e }
        });
        Inertia {
            mass: S::zero(),
            first_moment,
            rotational,
        }
    }
}

impl<S: Scalar> Transform<S> {
    /// `self⁻¹ = (Rᵀ, −Rᵀ p)`.
    pub fn inverse(&self) -> Transform<S> {
        let r = core::array::from_fn(|i| core::array::from_fn(|j| self.r[j][i]));
        let rp = mv(&r, &self.p);
        Transform {
            r,
            p: vsub(&vzero(), &rp),
        }
    }

    /// The model's constant inertia of a body moved by `self`, through its
    /// centre of mass: `c' = R c + p`, `I' = R I_c Rᵀ + m (|c'|² 1 − c' c'ᵀ)`,
    /// with `c` and `I_c` folded from the constants. About 40 operations
    /// fewer than [`Transform::act_inertia`] of [`Inertia::constant`], whose
    /// form also serves inertias given as scalars (where `c = h / m` would
    /// divide); a massless body takes that form.
    pub fn act_body_inertia(&self, inertia: &symdyn_model::Inertia) -> Inertia<S> {
        let m = inertia.mass;
        if m <= 0.0 {
            return self.act_inertia(&Inertia::constant(inertia));
        }
        // As the constants Inertia::constant holds: h = m c, I_o.
        let c = (inertia.com * m) / m;
        let about_com = inertia.inertia_about_origin()
            - (nalgebra::Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
        let (r, p) = (&self.r, &self.p);
        let rc = mv(r, &crate::algebra::vconst(&c));
        let c_new = vadd(&rc, p);
        let ri = mm(r, &crate::algebra::mconst(&about_com));
        let first_moment = vscale(S::constant(m), &c_new);
        let hc = dot(&first_moment, &c_new);
        let rotational = symmetric(|i, j| {
            let rir = dot(&ri[i], &r[j]);
            let hicj = first_moment[i] * c_new[j];
            let e = rir - hicj;
            if i == j { e + hc } else { e }
        });
        Inertia {
            mass: S::constant(m),
            first_moment,
            rotational,
        }
    }
}
