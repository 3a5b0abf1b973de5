//! Spatial (6-D) vector algebra in Featherstone's notation, on stack-allocated
//! nalgebra types.
//!
//! A spatial vector is a pair of 3-vectors, angular part first:
//!
//! - [`Motion`] `(ω, v)`: angular velocity and the linear velocity of the
//!   point at the frame's origin (or the accelerations of the same);
//! - [`Force`] `(n, f)`: the moment about the frame's origin and the force.
//!
//! Both are stored as two [`Vector3`] rather than one `Vector6` because every
//! operation below (cross products, changes of frame) works block-wise on the
//! two halves; [`Motion::to_vector`] and friends give the 6-vector, ordered
//! `[angular; linear]`, when a 6×6 matrix is needed.
//!
//! Changes of frame use the model's [`RigidTransform`] `T = (R, p)`, which maps
//! child coordinates to parent coordinates (`x_parent = R x_child + p`). As in
//! Pinocchio, `act_*` carries a quantity from child to parent coordinates and
//! `inv_act_*` from parent to child; no 6×6 Plücker matrix is formed except
//! where a 6×6 operator itself has to change frame ([`RigidTransform::inv_act_matrix6`]).

use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::inertia::Inertia;
use crate::transform::RigidTransform;

/// A spatial motion vector (velocity or acceleration): angular part `ω`, and
/// linear part `v`, the velocity of the body-fixed point at the frame origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Angular velocity `ω` (rad/s) or angular acceleration.
    pub angular: Vector3<f64>,
    /// Linear velocity (m/s) of the point at the frame origin, or its acceleration.
    pub linear: Vector3<f64>,
}

/// A spatial force vector: moment `n` about the frame origin and force `f`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Force {
    /// Moment about the frame origin, N·m.
    pub angular: Vector3<f64>,
    /// Force, N.
    pub linear: Vector3<f64>,
}

impl Default for Motion {
    fn default() -> Self {
        Self::zero()
    }
}

impl Default for Force {
    fn default() -> Self {
        Self::zero()
    }
}

impl Motion {
    /// A motion vector from its angular and linear parts.
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Self { angular, linear }
    }

    /// The zero motion.
    pub fn zero() -> Self {
        Self::new(Vector3::zeros(), Vector3::zeros())
    }

    /// From a 6-vector `[angular; linear]`.
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self::new(v.fixed_rows::<3>(0).into(), v.fixed_rows::<3>(3).into())
    }

    /// The 6-vector `[angular; linear]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        out.fixed_rows_mut::<3>(0).copy_from(&self.angular);
        out.fixed_rows_mut::<3>(3).copy_from(&self.linear);
        out
    }

    /// Motion cross product `self × m = (ω×ω_m, ω×v_m + v×ω_m)`: the rate of
    /// change of `m`, fixed in a frame that moves with velocity `self`.
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion::new(
            self.angular.cross(&m.angular),
            self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
        )
    }

    /// Force cross product `self ×* f = (ω×n + v×f, ω×f)`: the rate of change
    /// of `f`, fixed in a frame that moves with velocity `self`.
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(
            self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
            self.angular.cross(&f.linear),
        )
    }

    /// The power pairing `m · f = ω·n + v·f` (frame independent).
    pub fn dot(&self, f: &Force) -> f64 {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }

    /// The 6×6 matrix of `m ↦ self × m`:
    /// `[[ω×, 0], [v×, ω×]]`.
    pub fn cross_matrix(&self) -> Matrix6<f64> {
        let w = self.angular.cross_matrix();
        let v = self.linear.cross_matrix();
        block_matrix(&w, &Matrix3::zeros(), &v, &w)
    }

    /// The 6×6 matrix of `f ↦ self ×* f`:
    /// `[[ω×, v×], [0, ω×]] = −(self×)ᵀ`.
    pub fn cross_force_matrix(&self) -> Matrix6<f64> {
        let w = self.angular.cross_matrix();
        let v = self.linear.cross_matrix();
        block_matrix(&w, &v, &Matrix3::zeros(), &w)
    }
}

impl Force {
    /// A force vector from its moment and force parts.
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Self { angular, linear }
    }

    /// The zero force.
    pub fn zero() -> Self {
        Self::new(Vector3::zeros(), Vector3::zeros())
    }

    /// From a 6-vector `[moment; force]`.
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self::new(v.fixed_rows::<3>(0).into(), v.fixed_rows::<3>(3).into())
    }

    /// The 6-vector `[moment; force]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        out.fixed_rows_mut::<3>(0).copy_from(&self.angular);
        out.fixed_rows_mut::<3>(3).copy_from(&self.linear);
        out
    }

    /// The 6×6 matrix `self ×̄` of the map `m ↦ m ×* self` (the force cross
    /// product read as a function of the motion):
    /// `[[−n×, −f×], [−f×, 0]]`. It is skew-symmetric.
    pub fn cross_bar_matrix(&self) -> Matrix6<f64> {
        let n = -self.angular.cross_matrix();
        let f = -self.linear.cross_matrix();
        block_matrix(&n, &f, &f, &Matrix3::zeros())
    }
}

/// `[[a, b], [c, d]]` from four 3×3 blocks.
fn block_matrix(
    a: &Matrix3<f64>,
    b: &Matrix3<f64>,
    c: &Matrix3<f64>,
    d: &Matrix3<f64>,
) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(b);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(c);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(d);
    m
}

macro_rules! vector_ops {
    ($t:ident) => {
        impl Add for $t {
            type Output = $t;
            fn add(self, rhs: $t) -> $t {
                $t::new(self.angular + rhs.angular, self.linear + rhs.linear)
            }
        }
        impl Sub for $t {
            type Output = $t;
            fn sub(self, rhs: $t) -> $t {
                $t::new(self.angular - rhs.angular, self.linear - rhs.linear)
            }
        }
        impl Neg for $t {
            type Output = $t;
            fn neg(self) -> $t {
                $t::new(-self.angular, -self.linear)
            }
        }
        impl Mul<f64> for $t {
            type Output = $t;
            fn mul(self, s: f64) -> $t {
                $t::new(self.angular * s, self.linear * s)
            }
        }
        impl AddAssign for $t {
            fn add_assign(&mut self, rhs: $t) {
                self.angular += rhs.angular;
                self.linear += rhs.linear;
            }
        }
        impl SubAssign for $t {
            fn sub_assign(&mut self, rhs: $t) {
                self.angular -= rhs.angular;
                self.linear -= rhs.linear;
            }
        }
    };
}
vector_ops!(Motion);
vector_ops!(Force);

/// The spatial inertia of a rigid body about a frame's origin, in that
/// frame's axes.
///
/// Stored as mass `m`, first moment of mass `h = m c` and rotational inertia
/// `I_o` about the origin, rather than as `(m, c, I_c)`: in this form spatial
/// inertias simply add (composite bodies) and a massless body, whose centre of
/// mass is undefined, is the plain zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialInertia {
    /// Mass `m`, kg.
    pub mass: f64,
    /// First moment of mass `h = m c`, kg·m (`c` the centre of mass).
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about the frame origin, `I_o = I_c + m (|c|² 1 − c cᵀ)`, kg·m².
    pub rotational: Matrix3<f64>,
}

impl Default for SpatialInertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl From<&Inertia> for SpatialInertia {
    fn from(i: &Inertia) -> Self {
        Self {
            mass: i.mass,
            first_moment: i.com * i.mass,
            rotational: i.inertia_about_origin(),
        }
    }
}

impl From<Inertia> for SpatialInertia {
    fn from(i: Inertia) -> Self {
        Self::from(&i)
    }
}

impl SpatialInertia {
    /// The inertia of nothing.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            rotational: Matrix3::zeros(),
        }
    }

    /// The spatial inertia of the 10 inertial parameters
    /// `[m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]` (Pinocchio's
    /// order; the rotational inertia about the frame's origin). Any 10 numbers
    /// give one, physical or not, so it also stands for a regressor column
    /// (one parameter 1, the others 0) or a difference of two bodies.
    pub fn from_params(p: &[f64; 10]) -> Self {
        Self {
            mass: p[0],
            first_moment: Vector3::new(p[1], p[2], p[3]),
            rotational: Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]),
        }
    }

    /// The 10 inertial parameters, the inverse of [`SpatialInertia::from_params`]
    /// (the rotational inertia read from its upper triangle).
    pub fn to_params(&self) -> [f64; 10] {
        let (h, i) = (&self.first_moment, &self.rotational);
        [
            self.mass,
            h[0],
            h[1],
            h[2],
            i[(0, 0)],
            i[(0, 1)],
            i[(1, 1)],
            i[(0, 2)],
            i[(1, 2)],
            i[(2, 2)],
        ]
    }

    /// The 6×6 matrix `[[I_o, h×], [−h×, m 1]]` acting on `[ω; v]`.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let h = self.first_moment.cross_matrix();
        block_matrix(
            &self.rotational,
            &h,
            &-h,
            &(Matrix3::identity() * self.mass),
        )
    }

    /// Kinetic energy `½ vᵀ I v` of the body moving with velocity `v`.
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&(*self * *v))
    }

    /// The 6×6 factor `B(I, v)` of the Coriolis matrix (Echeandia & Wensing 2021):
    ///
    /// `B(I, v) = ½ [ (v×*) I − I (v×) + (I v)×̄ ]`.
    ///
    /// With spatial Jacobians and `J̇` their (inertial-frame) time derivative,
    /// `C = Σ_b J_bᵀ (I_b J̇_b + B(I_b, v_b) J_b)` is the Coriolis matrix of
    /// Christoffel symbols. `B v = v ×* I v` gives the right bias force; the
    /// symmetric part `½[(v×*) I − I (v×)] = ½ d/dt I` gives `Ṁ = C + Cᵀ`; and
    /// the skew term `½ (I v)×̄` is what makes `C(q, x) y = C(q, y) x`, i.e.
    /// `Γ_ijk = Γ_ikj`. Every term is frame-covariant, so the formula holds in
    /// body coordinates too.
    pub fn coriolis_factor(&self, v: &Motion) -> Matrix6<f64> {
        let i = self.to_matrix();
        let iv = (*self * *v).cross_bar_matrix();
        (v.cross_force_matrix() * i - i * v.cross_matrix() + iv) * 0.5
    }
}

/// `I v = (I_o ω + h × v, m v − h × ω)`: momentum for a velocity, or the
/// inertial force for an acceleration.
impl Mul<Motion> for SpatialInertia {
    type Output = Force;
    fn mul(self, m: Motion) -> Force {
        let h = &self.first_moment;
        Force::new(
            self.rotational * m.angular + h.cross(&m.linear),
            m.linear * self.mass - h.cross(&m.angular),
        )
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    fn add(self, rhs: SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + rhs.mass,
            first_moment: self.first_moment + rhs.first_moment,
            rotational: self.rotational + rhs.rotational,
        }
    }
}

impl AddAssign for SpatialInertia {
    fn add_assign(&mut self, rhs: SpatialInertia) {
        *self = *self + rhs;
    }
}

/// Changes of frame for spatial quantities. `self = (R, p)` maps child
/// coordinates to parent coordinates, as everywhere in the [`Model`](crate::Model).
impl RigidTransform {
    /// A motion given in child coordinates, in parent coordinates:
    /// `ω_p = R ω`, `v_p = R v + p × ω_p` (the velocity of the point at the
    /// parent origin, which sits at `−p` from the child origin).
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        Motion::new(w, self.rotation * m.linear + self.translation.cross(&w))
    }

    /// A motion given in parent coordinates, in child coordinates:
    /// `ω_c = Rᵀ ω`, `v_c = Rᵀ (v − p × ω)`.
    pub fn inv_act_motion(&self, m: &Motion) -> Motion {
        let rt = self.rotation.transpose();
        Motion::new(
            rt * m.angular,
            rt * (m.linear - self.translation.cross(&m.angular)),
        )
    }

    /// A force given in child coordinates, in parent coordinates:
    /// `f_p = R f`, `n_p = R n + p × f_p` (moment moved to the parent origin).
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rotation * f.linear;
        Force::new(
            self.rotation * f.angular + self.translation.cross(&lin),
            lin,
        )
    }

    /// A force given in parent coordinates, in child coordinates:
    /// `f_c = Rᵀ f`, `n_c = Rᵀ (n − p × f)`.
    pub fn inv_act_force(&self, f: &Force) -> Force {
        let rt = self.rotation.transpose();
        Force::new(
            rt * (f.angular - self.translation.cross(&f.linear)),
            rt * f.linear,
        )
    }

    /// A spatial inertia given in child coordinates, in parent coordinates:
    /// `h_p = R h + m p` and, with `r = R h`,
    /// `I_p = R I_o Rᵀ − (r× p× + p× r×) − m p× p×`
    /// (the parallel-axis theorem written with `h`, so it holds for `m = 0`).
    pub fn act_inertia(&self, i: &SpatialInertia) -> SpatialInertia {
        let r = self.rotation * i.first_moment;
        let px = self.translation.cross_matrix();
        let rx = r.cross_matrix();
        SpatialInertia {
            mass: i.mass,
            first_moment: r + self.translation * i.mass,
            rotational: self.rotation * i.rotational * self.rotation.transpose()
                - (rx * px + px * rx)
                - px * px * i.mass,
        }
    }

    /// The 6×6 Plücker matrix `ᶜX_p` of [`RigidTransform::inv_act_motion`]
    /// (parent → child coordinates for motions):
    /// `[[Rᵀ, 0], [−Rᵀ p×, Rᵀ]]`.
    ///
    /// A 6×6 operator `A` from motions to forces (an inertia, or the factor of
    /// [`SpatialInertia::coriolis_factor`]) given in child coordinates reads
    /// `Xᵀ A X` in parent coordinates, with `X` this matrix.
    pub fn inv_act_matrix6(&self) -> Matrix6<f64> {
        let rt = self.rotation.transpose();
        block_matrix(
            &rt,
            &Matrix3::zeros(),
            &(-rt * self.translation.cross_matrix()),
            &rt,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn transform() -> RigidTransform {
        RigidTransform::from_rpy_xyz([0.3, -1.1, 2.0], [0.4, -0.2, 0.7])
    }

    fn motion() -> Motion {
        Motion::new(Vector3::new(0.3, -0.5, 0.8), Vector3::new(-1.2, 0.4, 0.9))
    }

    fn force() -> Force {
        Force::new(Vector3::new(0.7, 0.1, -0.6), Vector3::new(0.2, -0.9, 1.3))
    }

    fn inertia() -> SpatialInertia {
        SpatialInertia::from(&Inertia {
            mass: 1.7,
            com: Vector3::new(0.1, -0.3, 0.25),
            inertia: Matrix3::new(0.3, 0.02, -0.01, 0.02, 0.25, 0.03, -0.01, 0.03, 0.2),
        })
    }

    fn close(a: &Vector6<f64>, b: &Vector6<f64>) {
        assert!((a - b).norm() <= 1e-14 * (1.0 + a.norm()), "{a} vs {b}");
    }

    #[test]
    fn params_round_trip_and_order() {
        let i = inertia();
        let p = i.to_params();
        assert_eq!(SpatialInertia::from_params(&p), i);
        assert_eq!(p[0], 1.7);
        assert_eq!([p[1], p[2], p[3]], [0.1 * 1.7, -0.3 * 1.7, 0.25 * 1.7]);
        let r = i.rotational;
        assert_eq!(
            [p[4], p[5], p[6], p[7], p[8], p[9]],
            [
                r[(0, 0)],
                r[(0, 1)],
                r[(1, 1)],
                r[(0, 2)],
                r[(1, 2)],
                r[(2, 2)]
            ]
        );
    }

    #[test]
    fn transforms_invert_and_preserve_power() {
        let t = transform();
        let (m, f) = (motion(), force());
        close(
            &t.inv_act_motion(&t.act_motion(&m)).to_vector(),
            &m.to_vector(),
        );
        close(
            &t.inv_act_force(&t.act_force(&f)).to_vector(),
            &f.to_vector(),
        );
        let p = t.act_motion(&m).dot(&t.act_force(&f));
        assert!((p - m.dot(&f)).abs() < 1e-14);
        close(
            &t.inv_act_motion(&m).to_vector(),
            &(t.inv_act_matrix6() * m.to_vector()),
        );
    }

    #[test]
    fn cross_products_match_matrices() {
        let (m, f) = (motion(), force());
        let n = Motion::new(Vector3::new(-0.2, 0.6, 0.1), Vector3::new(0.5, 0.5, -0.3));
        close(
            &m.cross(&n).to_vector(),
            &(m.cross_matrix() * n.to_vector()),
        );
        close(
            &m.cross_force(&f).to_vector(),
            &(m.cross_force_matrix() * f.to_vector()),
        );
        close(
            &m.cross_force(&f).to_vector(),
            &(f.cross_bar_matrix() * m.to_vector()),
        );
        let skew = f.cross_bar_matrix() + f.cross_bar_matrix().transpose();
        assert!(skew.norm() == 0.0);
    }

    #[test]
    fn inertia_matrix_and_change_of_frame() {
        let (t, i, m) = (transform(), inertia(), motion());
        close(&(i * m).to_vector(), &(i.to_matrix() * m.to_vector()));
        // I_p v_p = X* (I_c (X⁻¹ v_p)): the inertia moved to the parent frame
        // gives the momentum of the same motion, moved to the parent frame.
        let lhs = t.act_inertia(&i) * m;
        let rhs = t.act_force(&(i * t.inv_act_motion(&m)));
        close(&lhs.to_vector(), &rhs.to_vector());
        let x = t.inv_act_matrix6();
        close(
            &(t.act_inertia(&i).to_matrix() * m.to_vector()),
            &(x.transpose() * i.to_matrix() * x * m.to_vector()),
        );
    }

    #[test]
    fn coriolis_factor_gives_bias_force() {
        let (i, v) = (inertia(), motion());
        let b = i.coriolis_factor(&v);
        close(&(b * v.to_vector()), &v.cross_force(&(i * v)).to_vector());
    }
}
